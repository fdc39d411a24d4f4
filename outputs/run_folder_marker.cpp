#include "outputs/run_folder_marker.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <string_view>

namespace railcosim::outputs {
namespace {
namespace fs = std::filesystem;

// `file` is a regular file (not a link) whose first line starts with `text`.
bool first_line_starts(const fs::path& file, std::string_view text) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) return false;
  std::ifstream in(file, std::ios::binary);
  std::string first;
  std::getline(in, first);
  return first.rfind(text, 0) == 0;
}

// Every name railcosim writes into a run folder (run_folder_marker.h lists the writers).
constexpr std::array<std::string_view, 13> kOwnFiles{
    kRunFolderMarker, "timeseries.csv", "packets.csv", "events.csv",     "packets.pcap", "results.mat", "scenario.yaml",
    "summary.json",   "report.html",    "report.md",   "endpoints.json", "live.json",    "live.keys"};

// external-N.key: the key of train N's external controller (live --external N).
bool is_external_key(std::string_view name) {
  constexpr std::string_view head = "external-", tail = ".key";
  if (name.size() <= head.size() + tail.size() || name.substr(0, head.size()) != head ||
      name.substr(name.size() - tail.size()) != tail) {
    return false;
  }
  const std::string_view n = name.substr(head.size(), name.size() - head.size() - tail.size());
  return std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_own_file_name(std::string_view name) {
  constexpr std::string_view tmp = ".tmp";
  if (name.size() > tmp.size() && name.substr(name.size() - tmp.size()) == tmp) name.remove_suffix(tmp.size());
  return std::find(kOwnFiles.begin(), kOwnFiles.end(), name) != kOwnFiles.end() || is_external_key(name);
}

}  // namespace

bool has_run_folder_marker(const fs::path& dir) {
  return first_line_starts(dir / kRunFolderMarker, "railcosim run folder");
}

bool is_figures_folder(const fs::path& dir) {
  if (!first_line_starts(dir / kFiguresFolderMarker, kFiguresFolderMarkerText)) return false;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename() == kFiguresFolderMarker) continue;
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file(ec) || e.is_symlink(ec) || (ext != ".svg" && ext != ".pdf" && ext != ".png")) return false;
  }
  return !ec;
}

std::vector<std::string> foreign_entries(const fs::path& dir, std::error_code& ec) {
  std::vector<std::string> foreign;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code type_ec;
    const fs::file_status s = it->symlink_status(type_ec);
    if (fs::is_regular_file(s) && is_own_file_name(name)) continue;
    if (fs::is_directory(s) && is_figures_folder(it->path())) continue;
    foreign.push_back(fs::is_directory(s) ? name + "/" : name);
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

std::string few_of(const std::vector<std::string>& names) {
  constexpr std::size_t kFew = 3;
  std::string text;
  for (std::size_t i = 0; i < names.size() && i < kFew; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > kFew) text += " and " + std::to_string(names.size() - kFew) + " more";
  return text;
}

}  // namespace railcosim::outputs
