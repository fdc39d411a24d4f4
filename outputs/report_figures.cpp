#include "outputs/report_figures.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/report_plots.h"
#include "outputs/run.h"
#include "outputs/svg_plot.h"

extern char** environ;

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = ".railcosim-figures";
constexpr const char* kMarkerText = "railcosim figures folder";

bool ours_or_empty(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_empty(dir, ec) && !ec) return true;
  std::ifstream in(dir / kMarker);
  std::string line;
  return std::getline(in, line) && line.rfind(kMarkerText, 0) == 0;
}

// rsvg-convert (librsvg, Debian's librsvg2-bin) on PATH: SVG → PDF / PNG without a browser.
// Spawned directly (no shell), so a file name is never interpreted.
std::string find_on_path(const char* program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(start, end - start).empty() ? "." : dirs.substr(start, end - start)) / program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

void convert(const std::string& rsvg, const fs::path& svg, const fs::path& out, const char* format) {
  std::vector<std::string> args{rsvg, "-f", format, "-o", out.string(), svg.string()};
  if (std::string(format) == "png") args.insert(args.begin() + 1, {"-z", "2"});  // 2×: sharp in a paper
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, rsvg.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) throw std::runtime_error("cannot run " + rsvg + ": " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::is_regular_file(out, ec) || fs::file_size(out, ec) == 0) {
    throw std::runtime_error(rsvg + " failed to convert " + svg.string() + " to " + format);
  }
}

}  // namespace

void check_figures_folder(const std::string& out_text) {
  const fs::path out = fs::absolute(fs::path(out_text)).lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st)) {
    throw OutputExistsError(out_text + " exists and is not a folder; give a new folder for the figures");
  }
  if (!ours_or_empty(out)) {
    throw OutputExistsError(out_text + " is a folder railcosim did not write figures into (no " + std::string(kMarker) +
                            "); give a new or empty folder");
  }
}

FigureFiles write_figures(const std::string& run_dir, const std::string& out_text) {
  const RunFolder folder = read_run_folder(run_dir);  // a damaged folder: nothing written
  check_figures_folder(out_text);
  const fs::path out = fs::absolute(fs::path(out_text)).lexically_normal();
  std::error_code ec;
  const fs::path parent = out.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  std::string tmpl = (parent / ("." + out.filename().string() + ".partial-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::runtime_error("cannot write the figures folder " + out_text + ": " + std::strerror(errno));
  }
  const fs::path tmp(tmpl);
  FigureFiles result;
  try {
    write_file_atomically((tmp / kMarker).string(), std::string(kMarkerText) + ", written by railcosim " +
                                                        railcosim_version() + " from " + run_dir + "\n");
    const std::string rsvg = find_on_path("rsvg-convert");
    if (rsvg.empty()) result.note = "rsvg-convert not found (Debian package librsvg2-bin): SVG only, no PDF or PNG";
    std::vector<std::string> names;
    for (const ReportPlot& plot : report_plots(folder.record, folder.series, folder.packets_recorded)) {
      const fs::path svg = tmp / (plot.file + ".svg");
      write_file_atomically(svg.string(), svg::standalone(plot.svg) + "\n");
      names.push_back(plot.file + ".svg");
      if (!rsvg.empty()) {
        convert(rsvg, svg, tmp / (plot.file + ".pdf"), "pdf");
        convert(rsvg, svg, tmp / (plot.file + ".png"), "png");
        names.push_back(plot.file + ".pdf");
        names.push_back(plot.file + ".png");
      }
    }
    // Commit: the old figures folder (ours or empty) aside, the new one in, the old one removed.
    fs::path old;
    if (fs::exists(out)) {
      old = parent / ("." + out.filename().string() + ".old-" + tmp.filename().string().substr(tmp.filename().string().size() - 6));
      fs::rename(out, old);
    }
    try {
      fs::rename(tmp, out);
    } catch (...) {
      if (!old.empty()) fs::rename(old, out, ec);  // the old figures stay where they were
      throw;
    }
    if (!old.empty()) fs::remove_all(old, ec);
    for (const std::string& n : names) result.written.push_back((out / n).string());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return result;
}

}  // namespace railcosim::outputs
