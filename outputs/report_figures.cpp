#include "outputs/report_figures.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/report_plots.h"
#include "outputs/run.h"
#include "outputs/run_folder_marker.h"
#include "outputs/svg_plot.h"

extern char** environ;

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = kFiguresFolderMarker;
constexpr const char* kMarkerText = kFiguresFolderMarkerText;

// OUT as named: absolute, without "." or a trailing "/".
fs::path named_path(const std::string& text) {
  fs::path p = fs::absolute(fs::path(text)).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

// The folder the figures go into (its name is what gets renamed): OUT, or the folder a symbolic
// link OUT points to (renaming the link itself would replace it with a folder; the link stays).
fs::path folder_path(const std::string& text) {
  const fs::path p = named_path(text);
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(p, ec)) && fs::is_directory(fs::status(p, ec))) {
    const fs::path target = fs::canonical(p, ec);
    if (!ec) return target;
  }
  return p;
}

// Empty, or ours: the marker and nothing but figure files beside it (a file of the user's, or a
// folder, would be deleted with it, so such a folder is not ours to replace).
bool ours_or_empty(const fs::path& dir) {
  std::error_code ec;
  return (fs::is_empty(dir, ec) && !ec) || is_figures_folder(dir);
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
  // cairo writes the time into a PDF unless SOURCE_DATE_EPOCH fixes it: the same figures give the
  // same bytes (a date the user set is kept).
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  if (std::getenv("SOURCE_DATE_EPOCH") == nullptr) env_text.emplace_back("SOURCE_DATE_EPOCH=0");
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, rsvg.c_str(), nullptr, nullptr, argv.data(), env.data());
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

void check_figures_folder(const std::string& out_text, const std::string& run_dir) {
  const fs::path out = folder_path(out_text);
  std::error_code ec;
  if (!run_dir.empty() && fs::weakly_canonical(out, ec) == fs::weakly_canonical(folder_path(run_dir), ec)) {
    throw OutputExistsError("--figures " + out_text + " is the run's own folder (--out " + run_dir +
                            "); give another folder for the figures, e.g. " + out.string() + "-figures");
  }
  const fs::file_status st = fs::symlink_status(out, ec);
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st)) {  // to no folder (folder_path follows one to a folder)
    const fs::path target = fs::read_symlink(out, ec);
    throw OutputExistsError(out_text + " is a symbolic link to " + target.string() + ", which " +
                            (fs::exists(fs::status(out, ec)) ? "is not a folder" : "does not exist") +
                            "; give a new folder for the figures, or a link to one");
  }
  if (!fs::is_directory(st)) {
    throw OutputExistsError(out_text + " exists and is not a folder; give a new folder for the figures");
  }
  if (!ours_or_empty(out)) {
    throw OutputExistsError(out_text + " is a folder railcosim did not write figures into (no " + std::string(kMarker) +
                            ", or files beside the figures that are not ours); give a new or empty folder");
  }
}

FigureFiles write_figures(const std::string& run_dir, const std::string& out_text) {
  const RunFolder folder = read_run_folder(run_dir);  // a damaged folder: nothing written
  check_figures_folder(out_text);
  const fs::path out = folder_path(out_text);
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
    std::vector<std::string> notes;
    if (rsvg.empty()) notes.push_back("rsvg-convert not found (Debian package librsvg2-bin): SVG only, no PDF or PNG");
    if (!folder.series.has_timeseries) notes.push_back("no time plots: the run folder has no timeseries.csv (outputs.files)");
    if (!folder.series.has_events) notes.push_back("no trigger-interval plot: the run folder has no events.csv (outputs.files)");
    for (const std::string& n : notes) result.note += (result.note.empty() ? "" : "; ") + n;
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
    for (const std::string& n : names) result.written.push_back((named_path(out_text) / n).string());  // as named
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return result;
}

}  // namespace railcosim::outputs
