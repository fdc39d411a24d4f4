#include "campaigns/merge_staging.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

#include "outputs/run_folder_marker.h"

namespace railcosim::campaigns {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLock = ".lock";
constexpr int kAttempts = 100;

fs::path parent_of(const fs::path& target) { return target.has_parent_path() ? target.parent_path() : fs::path("."); }

std::string prefix_of(const fs::path& target) {
  std::string prefix = ".";  // appended, not operator+: GCC 12's false -Wrestrict (bug 105329)
  prefix += target.filename().string();
  prefix += ".merge-";
  return prefix;
}

// .NAME.merge- and six of mkdtemp's letters and digits, nothing more.
bool is_staging_name(const std::string& name, const std::string& prefix) {
  if (name.size() != prefix.size() + 6 || name.compare(0, prefix.size(), prefix) != 0) return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size()), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  });
}

// The file `fd` is open on is still linked at `path` (not removed, nor replaced, meanwhile).
bool still_at(int fd, const fs::path& path) {
  struct stat held {}, now {};
  return ::fstat(fd, &held) == 0 && held.st_nlink > 0 && ::lstat(path.c_str(), &now) == 0 &&
         now.st_dev == held.st_dev && now.st_ino == held.st_ino;
}

// What a merge writes into its folder (tools/railcosim/campaign_command.cpp): the database built
// under a temporary name (merge_databases) with SQLite's side files, the outputs and their
// temporaries (write_campaign_outputs), the lock.
bool is_merge_file(const std::string& name) {
  static const std::set<std::string> names = {
      kLock,           "campaign.sqlite",     "campaign.sqlite-journal",     "campaign.sqlite-wal",
      "campaign.sqlite-shm", "campaign.sqlite.tmp", "campaign.sqlite.tmp-journal", "campaign.sqlite.tmp-wal",
      "campaign.sqlite.tmp-shm", "summary.json", "summary.json.tmp", "runs.csv", "runs.csv.tmp", "report.html",
      "report.html.tmp"};
  return names.count(name) > 0;
}

// The entries of a merge's folder that a merge does not write there (see merge_staging.h),
// "runs/000002/notes.txt"-like, at most a few; `ec` set when something cannot be listed.
std::vector<std::string> not_written_by_merge(const fs::path& dir, std::error_code& ec) {
  std::vector<std::string> out;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code type_ec;
    const fs::file_status s = it->symlink_status(type_ec);
    if (fs::is_regular_file(s) && is_merge_file(name)) continue;
    if (!(fs::is_directory(s) && name == "runs")) {
      out.push_back(fs::is_directory(s) ? name + "/" : name);
      continue;
    }
    for (fs::directory_iterator run(it->path(), ec); !ec && run != end; run.increment(ec)) {
      const std::string run_name = run->path().filename().string();
      const bool digits = !run_name.empty() && run_name.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || !fs::is_directory(run->symlink_status(type_ec))) {
        out.push_back("runs/" + run_name);
        continue;
      }
      for (const std::string& foreign : outputs::foreign_entries(run->path(), ec)) out.push_back("runs/" + run_name + "/" + foreign);
    }
  }
  return out;
}

// One leftover: removed if merge_staging.h's rules allow, else left with why; nothing if it is gone
// (another merge removed it meanwhile).
std::optional<MergeLeftover> clean(const fs::path& path) {
  MergeLeftover l{path, false, ""};
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return std::nullopt;
  if (!S_ISDIR(st.st_mode)) {
    l.why_left = "it is not a folder";
    return l;
  }
  if (st.st_uid != ::geteuid()) {
    l.why_left = "it is another user's";
    return l;
  }
  const fs::path lock = path / kLock;
  const int fd = ::open(lock.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) {
      // Empty: a merge killed as it started, or one about to make its .lock (it then makes
      // another folder). rmdir removes only an empty folder.
      if (::rmdir(path.c_str()) == 0) {
        l.removed = true;
        return l;
      }
      if (errno == ENOENT) return std::nullopt;
      l.why_left = "it holds no .lock (a merge always makes one first), so whether a merge still uses it cannot be told";
      return l;
    }
    l.why_left = "its .lock cannot be opened: " + std::string(std::strerror(error));
    return l;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }  // drops the lock
  } closer{fd};
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    l.why_left = errno == EWOULDBLOCK ? "a merge still running holds its .lock"
                                      : "its .lock cannot be locked: " + std::string(std::strerror(errno));
    return l;
  }
  if (!still_at(fd, lock)) return std::nullopt;  // removed by another merge while we opened it
  std::error_code ec;
  const std::vector<std::string> foreign = not_written_by_merge(path, ec);
  if (ec) {
    l.why_left = "it cannot be listed: " + ec.message();
    return l;
  }
  if (!foreign.empty()) {
    l.why_left = "it holds " + outputs::few_of(foreign) + ", which merge does not write";
    return l;
  }
  fs::remove_all(path, ec);
  if (ec) l.why_left = "it cannot be removed: " + ec.message();
  else l.removed = true;
  return l;
}

}  // namespace

MergeStaging::MergeStaging(const fs::path& target) {
  const fs::path parent = parent_of(target);
  fs::create_directories(parent);
  for (int attempt = 1;; ++attempt) {
    std::string pattern = (parent / (prefix_of(target) + "XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) {
      throw std::runtime_error("cannot create a folder next to " + target.string() + ": " + std::strerror(errno));
    }
    const fs::path dir = pattern;
    const fs::path lock = dir / kLock;
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int error = errno;
      if (error == ENOENT && attempt < kAttempts) continue;  // removed, empty, by another merge: make another
      std::error_code ec;
      fs::remove(dir, ec);
      throw std::runtime_error("cannot create " + lock.string() + ": " + std::strerror(error));
    }
    // Waits while another merge checks this folder for a leftover (it holds the lock briefly). A
    // file system without flock leaves the folder unlocked: a later merge then cannot lock its
    // .lock either, and leaves the folder alone.
    while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
    }
    if (still_at(fd, lock)) {
      dir_ = dir;
      lock_fd_ = fd;
      return;
    }
    ::close(fd);  // that merge took it for a leftover (nothing in it but .lock) and removed it
    if (attempt >= kAttempts) throw std::runtime_error("cannot create a folder next to " + target.string() + " that stays");
  }
}

MergeStaging::~MergeStaging() {
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void MergeStaging::renamed() {
  dir_.clear();
  ::close(lock_fd_);
  lock_fd_ = -1;
}

std::vector<MergeLeftover> remove_merge_leftovers(const fs::path& target) {
  std::vector<MergeLeftover> out;
  const std::string prefix = prefix_of(target);
  std::vector<fs::path> candidates;
  std::error_code ec;
  for (fs::directory_iterator it(parent_of(target), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (is_staging_name(name, prefix)) candidates.push_back(target.has_parent_path() ? target.parent_path() / name : fs::path(name));
  }
  std::sort(candidates.begin(), candidates.end());
  for (const fs::path& p : candidates) {
    if (std::optional<MergeLeftover> l = clean(p)) out.push_back(std::move(*l));
  }
  return out;
}

}  // namespace railcosim::campaigns
