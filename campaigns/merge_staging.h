#pragma once
// The hidden folder next to OUT in which `railcosim merge` builds OUT, renamed to OUT when
// complete: .NAME.merge-XXXXXX (mkdtemp: never a name someone else uses). From its creation it holds
// a .lock that the merge holds (flock, dropped by the kernel when the process dies), so that a later
// merge into the same OUT can tell the folder of a merge that was killed from that of one still
// running, and remove it. The .lock is renamed along and stays as OUT's own (every campaign folder
// has one, campaign_folder.h): removing it first left a folder without it, which no later merge
// may remove, whenever a merge was killed between that and the rename.
//
// A later merge removes such a leftover only if all of this holds: its name is exactly
// .NAME.merge-XXXXXX (six of mkdtemp's letters and digits), it is a folder (not a link) of this
// user, its .lock exists and no process holds it (taken here while the folder is checked and
// removed), and it holds nothing but what a merge writes there — .lock, campaign.sqlite with its
// temporary and SQLite's side files, summary.json, runs.csv and report.html with their .tmp, and
// runs/ with run folders (digits) holding only railcosim's own files (outputs/run_folder_marker.h).
// An empty folder is removed too (rmdir: only if still empty; a merge that had just created it
// makes another). Anything else is left as it is and named.
#include <filesystem>
#include <string>
#include <vector>

namespace railcosim::campaigns {

class MergeStaging {
 public:
  // Creates and locks the folder next to `target` (OUT, normalised: a file name, no trailing
  // '/'). Throws std::runtime_error naming OUT if it cannot.
  explicit MergeStaging(const std::filesystem::path& target);
  // Removes the folder unless renamed() was called.
  ~MergeStaging();
  MergeStaging(const MergeStaging&) = delete;
  MergeStaging& operator=(const MergeStaging&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // After a successful rename to OUT: nothing left to remove; drops the lock (OUT/.lock stays).
  void renamed();

 private:
  std::filesystem::path dir_;
  int lock_fd_ = -1;
};

// What became of a leftover folder of an interrupted merge next to OUT.
struct MergeLeftover {
  std::filesystem::path path;
  bool removed = false;
  std::string why_left;  // when not removed: why (in use, holds a file merge does not write, ...)
};

// The folders next to `target` named like a MergeStaging of it: those the rules above allow are
// removed, the others left and described. Never throws (an error is a folder left, with why).
std::vector<MergeLeftover> remove_merge_leftovers(const std::filesystem::path& target);

}  // namespace railcosim::campaigns
