#include "campaigns/kept_runs_merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>

#include "campaigns/results_db.h"

namespace railcosim::campaigns {
namespace fs = std::filesystem;
namespace {

// Every entry under `dir`, as a path relative to it, sorted; a folder with a trailing '/', and
// anything but a regular file or a folder (a symbolic link, ...) with " (not a file)".
std::vector<std::string> entries_of(const fs::path& dir) {
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {  // links not followed
    const fs::file_status s = e.symlink_status();
    const std::string name = e.path().lexically_relative(dir).generic_string();
    if (fs::is_directory(s)) out.push_back(name + "/");
    else if (fs::is_regular_file(s)) out.push_back(name);
    else out.push_back(name + " (not a file)");
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text(fs::file_size(path), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in || in.peek() != std::ifstream::traits_type::eof()) {
    throw fs::filesystem_error("cannot read", path, std::make_error_code(std::errc::io_error));
  }
  return text;
}

// summary.json with every value of "wall_time_s" masked (as tools/check-output-identity.sh does).
std::string without_wall_time(std::string text) {
  static const std::string key = "\"wall_time_s\": ";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
    at += key.size();
    text.erase(at, text.find_first_of(",\n}", at) - at);  // to the end if none (npos - at: the rest)
  }
  return text;
}

bool same_bytes(const fs::path& a, const fs::path& b) {
  if (a.filename() == "summary.json") return without_wall_time(file_text(a)) == without_wall_time(file_text(b));
  // results.mat holds summary.json as a zlib-compressed struct, its wall time included: two
  // executions of one run never give the same bytes (tools/check-output-identity.sh skips it
  // too). What it holds is compared through summary.json and the CSVs it is made from.
  if (a.filename() == "results.mat") return true;
  if (fs::file_size(a) != fs::file_size(b)) return false;
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  std::string ba(1 << 16, '\0'), bb(1 << 16, '\0');
  while (fa && fb) {
    fa.read(ba.data(), static_cast<std::streamsize>(ba.size()));
    fb.read(bb.data(), static_cast<std::streamsize>(bb.size()));
    if (fa.gcount() != fb.gcount() || ba.compare(0, static_cast<std::size_t>(fa.gcount()), bb, 0,
                                                 static_cast<std::size_t>(fb.gcount())) != 0)
      return false;
  }
  if (fa.bad() || fb.bad()) throw fs::filesystem_error("cannot read", a, b, std::make_error_code(std::errc::io_error));
  return true;
}

// How the run folders `a` and `b` differ (the first difference), or nothing if they do not.
std::optional<std::string> difference(const fs::path& a, const fs::path& b) {
  const std::vector<std::string> ea = entries_of(a), eb = entries_of(b);
  std::vector<std::string> only_a, only_b;
  std::set_difference(ea.begin(), ea.end(), eb.begin(), eb.end(), std::back_inserter(only_a));
  std::set_difference(eb.begin(), eb.end(), ea.begin(), ea.end(), std::back_inserter(only_b));
  if (!only_a.empty()) return only_a.front() + " is only in " + a.string();
  if (!only_b.empty()) return only_b.front() + " is only in " + b.string();
  for (const std::string& name : ea) {
    if (name.back() == '/' || name.ends_with(" (not a file)")) continue;
    if (!same_bytes(a / name, b / name)) return name + " differs";
  }
  return std::nullopt;
}

}  // namespace

void merge_kept_runs(const std::string& out_dir, const std::vector<std::string>& inputs) {
  const fs::path out_runs = fs::path(out_dir) / "runs";
  for (const std::string& dir : inputs) {
    const fs::path runs = fs::path(dir) / "runs";
    if (!fs::is_directory(runs)) continue;
    fs::create_directories(out_runs);
    std::vector<fs::directory_entry> entries(fs::directory_iterator(runs), fs::directory_iterator{});
    std::sort(entries.begin(), entries.end());  // the first difference in run order
    for (const fs::directory_entry& entry : entries) {
      const std::string name = entry.path().filename().string();
      if (!entry.is_directory() || name.front() == '.') continue;  // a .partial of an interrupted run
      const fs::path to = out_runs / name;
      if (!fs::exists(to)) {
        fs::copy(entry.path(), to, fs::copy_options::recursive);
        continue;
      }
      // Kept by an input before: compared with that input's (the copy in OUT is its, unchanged).
      const auto first = std::find_if(inputs.begin(), inputs.end(), [&](const std::string& d) {
        return fs::is_directory(fs::path(d) / "runs" / name);
      });
      const fs::path kept = fs::path(*first) / "runs" / name;
      if (const auto why = difference(kept, entry.path())) {
        const std::string run = name.substr(std::min(name.find_first_not_of('0'), name.size() - 1));
        throw CampaignMismatchError("run " + run + " is kept in " + kept.string() + " and in " + entry.path().string() +
                                    " with different files (" + *why +
                                    "): a run in two folders must be the same run in both (were they run by "
                                    "different railcosim versions, or was one changed?); they cannot be merged");
      }
    }
  }
}

}  // namespace railcosim::campaigns
