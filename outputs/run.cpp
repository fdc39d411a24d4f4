#include "outputs/run.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "outputs/mat_writer.h"
#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/run_folder_marker.h"
#include "outputs/run_streams.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
namespace fs = std::filesystem;

// What is at a path, without following a symbolic link. Throws WriteError if it cannot be told.
fs::file_status status_of(const fs::path& p) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(p, ec);
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
    throw WriteError("cannot write the output folder " + p.string() + ": " + ec.message());
  }
  return s;
}

bool is_empty_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_empty(p, ec) && !ec;
}

const char* kind_of(const fs::file_status& s) {
  switch (s.type()) {
    case fs::file_type::regular: return "a plain file";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return "not a folder";
  }
}

// The refusal of a run folder `out` holding `foreign` (foreign_entries).
OutputExistsError holds_foreign(const fs::path& out, const std::vector<std::string>& foreign, bool campaign_run) {
  return OutputExistsError(out.string() + " holds " + few_of(foreign) + ", which railcosim does not write; " +
                           (campaign_run ? "the campaign replaces the folder of a run it has not recorded as a whole "
                                           "and would delete them: move them out of " + out.string()
                                         : "--force replaces a run folder as a whole and would delete them: move "
                                           "them out of " + out.string() + ", or choose another --out"));
}

// Throws OutputExistsError unless `out` is absent, or (with force) an empty folder or one railcosim
// run wrote holding nothing but railcosim's own entries (foreign_entries). Nothing is touched.
void check_replaceable(const fs::path& out, bool force, const std::string& note, bool campaign_run) {
  const fs::file_status s = status_of(out);
  if (!fs::exists(s)) return;
  if (!force) throw OutputExistsError(note + "output folder " + out.string() + " already exists; use --force to replace it");
  const std::string only = "; --force replaces only a folder written by railcosim run (one holding " +
                           std::string(kRunFolderMarker) + ")";
  if (fs::is_symlink(s)) {
    throw OutputExistsError(out.string() + " is a symbolic link" + only + "; give --out the folder itself");
  }
  if (!fs::is_directory(s)) throw OutputExistsError(out.string() + " exists and is not a folder (" + kind_of(s) + ")" + only);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out / "campaign.sqlite", ec))) {
    throw OutputExistsError(out.string() + " is a campaign folder (it holds campaign.sqlite), not a run folder" + only);
  }
  if (is_empty_folder(out)) return;
  if (!has_run_folder_marker(out)) {
    throw OutputExistsError(out.string() + " exists and is not a run folder (no " + kRunFolderMarker + " in it)" + only +
                            "; remove it yourself or choose another --out");
  }
  // The folder is replaced as a whole: what the user added to it would go with it.
  const std::vector<std::string> foreign = foreign_entries(out, ec);
  if (ec) throw WriteError("cannot read the output folder " + out.string() + ": " + ec.message());
  if (!foreign.empty()) throw holds_foreign(out, foreign, campaign_run);
}

// Throws OutputExistsError if `out` is, or is inside, the runs/ folder of a campaign: DIR/runs
// with DIR/campaign.sqlite (of any kind: a damaged one is still someone's campaign), at the real
// place (symbolic links resolved, so that no other spelling of the path slips through). That is a
// kept run's folder or where the campaign will keep one. Nothing is touched.
void check_not_campaign_run(const fs::path& out) {
  std::error_code ec;
  fs::path real = fs::weakly_canonical(fs::absolute(out, ec), ec);
  if (ec) real = fs::absolute(out, ec).lexically_normal();
  for (fs::path runs = real; runs.has_relative_path(); runs = runs.parent_path()) {
    if (runs.filename() != "runs") continue;
    const fs::path campaign = runs.parent_path();
    if (!fs::exists(fs::symlink_status(campaign / "campaign.sqlite", ec))) continue;
    const std::string name = real.filename().string();
    std::string what = "inside the kept run folders of the campaign in ";
    if (real.parent_path() == runs && name.find_first_not_of("0123456789") == std::string::npos) {
      const std::size_t digit = name.find_first_not_of('0');
      what = "the folder of run " + (digit == std::string::npos ? "0" : name.substr(digit)) + " of the campaign in ";
    }
    throw OutputExistsError(out.string() + " is " + what + campaign.string() + " (" +
                            (campaign / "campaign.sqlite").string() +
                            " refers to its run folders by their place): railcosim run and live never write a "
                            "campaign's run folders, with --force or not; copy the folder elsewhere, or choose "
                            "another --out");
  }
}

// Removes a hidden folder of an earlier run (.NAME.partial, or .NAME.old beside a complete NAME):
// only if it is empty, or railcosim wrote it (the marker) and it holds nothing but railcosim's.
void remove_leftover(const fs::path& p) {
  const fs::file_status s = status_of(p);
  if (!fs::exists(s)) return;
  if (!fs::is_directory(s) || !(has_run_folder_marker(p) || is_empty_folder(p))) {
    throw OutputExistsError(p.string() + " is in the way and was not written by railcosim run; remove it yourself");
  }
  std::error_code ec;
  const std::vector<std::string> foreign = foreign_entries(p, ec);
  if (ec) throw WriteError("cannot read the leftover " + p.string() + ": " + ec.message());
  if (!foreign.empty()) {
    throw OutputExistsError(p.string() + " is in the way and holds " + few_of(foreign) +
                            ", which railcosim does not write; move them out, or remove it yourself");
  }
  fs::remove_all(p, ec);
  if (ec) throw WriteError("cannot remove the leftover " + p.string() + ": " + ec.message());
}

// flock(2) on PARENT/.NAME.lock for the whole run: a second run into the same folder fails at once;
// the kernel drops the lock when the process ends, however it ends. The file stays (removing it
// would race with a process that has just opened it).
class FolderLock {
 public:
  FolderLock(const fs::path& lock, const fs::path& out) {
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw WriteError("cannot write the output folder " + out.string() + ": cannot create " + lock.string() + ": " +
                       std::strerror(errno));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK) {
        throw RunBusyError("another railcosim run is writing " + out.string() + " (" + lock.string() +
                           " is locked); wait for it to finish, or use another --out");
      }
      throw WriteError("cannot lock " + lock.string() + ": " + std::strerror(error));
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

void rename_or_throw(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw WriteError("cannot rename " + from.string() + " to " + to.string() + ": " + ec.message());
}

}  // namespace

RunRecord run_scenario(const scenarios::Scenario& scenario, const scenarios::RunOptions& options,
                       const RunHooks& hooks) {
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  fs::path out = fs::path(options.out_dir).lexically_normal();
  // "results/run/" names the folder "run": without this its filename would be empty.
  if (!out.has_filename() && out.has_parent_path()) out = out.parent_path();
  const std::string name = out.filename().string();
  if (name.empty() || name == "." || name == ".." || out == out.root_path()) {
    throw WriteError("cannot write the output folder " + options.out_dir +
                     ": --out must name a folder (not '.', '..' or '/')");
  }
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const fs::path tmp = parent / ("." + name + ".partial");
  const fs::path old = parent / ("." + name + ".old");

  // 1. Refusals that touch nothing: a campaign's run folder (unless the campaign writes it), an
  // existing out without --force, or one --force must not replace.
  if (!hooks.campaign_run) check_not_campaign_run(out);
  check_replaceable(out, options.force, "", hooks.campaign_run);
  // 2. Everything that could make the output unwritable shows now, before the simulation: the
  // parent folder, the lock file, the temporary folder and a first file in it.
  auto unwritable = [&](const std::string& why) {
    throw WriteError("cannot write the output folder " + out.string() + ": " + why);
  };
  {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) unwritable("cannot create " + parent.string() + ": " + ec.message());
  }
  const FolderLock lock(parent / ("." + name + ".lock"), out);
  // 3. Under the lock: finish what a killed run left. An old folder without the new one means a
  // kill between the two renames of the commit: it is the only copy, put it back.
  std::string note;
  if (fs::exists(status_of(old)) && !fs::exists(status_of(out))) {
    rename_or_throw(old, out);
    note = "restored " + out.string() + " from " + old.string() + " (a run was killed while replacing it); ";
    std::fprintf(stderr, "railcosim: %s\n", note.substr(0, note.size() - 2).c_str());
  }
  check_replaceable(out, options.force, note, hooks.campaign_run);
  remove_leftover(old);  // beside a complete out: the garbage of a finished commit
  remove_leftover(tmp);  // a run killed before its commit
  {
    std::error_code ec;
    fs::create_directory(tmp, ec);
    if (ec) unwritable("cannot create " + tmp.string() + ": " + ec.message());
  }
  RunRecord record;
  try {
    try {
      write_file_atomically((tmp / kRunFolderMarker).string(),
                            hooks.campaign_run
                                ? std::string("railcosim run folder, kept by a campaign, written by railcosim ") +
                                      railcosim_version() +
                                      " (`railcosim run` does not replace a campaign's run folders; docs/campaigns.md)\n"
                                : std::string("railcosim run folder, written by railcosim ") + railcosim_version() +
                                      " (`railcosim run --force` may replace this folder; docs/outputs.md)\n");
    } catch (const WriteError& e) {
      unwritable(e.what());
    }
    // Owned through a pointer so that it is gone (with its tables and network) before the report
    // and summary.json are written: a large fleet's peak memory is then the larger of the two.
    if (hooks.on_started) hooks.on_started(out.string(), tmp.string());
    auto simulation = std::make_unique<scenarios::Simulation>(
        scenario, scenario.simulation.seed, hooks.gains, hooks.simulation);
    std::optional<ReportSeries> series;  // the report's plots, kept after the simulation is gone
    {
      // The CSV files stream into tmp while the run goes (their temporary names are removed by
      // the streams if anything throws).
      RunStreams streams(*simulation, tmp.string(), options.write_report);
      streams.set_series_observer(hooks.series_observer);
      // The gains' verification (CSDP) needs nothing run() computes: in a second thread, while
      // the simulation runs (if run() throws, the future's destructor waits for it). At the lowest
      // priority: it takes a free core, but on a busy machine (all of a session's threads share
      // one scheduling group) it must not slow the simulation, whose time summary.json reports.
      std::future<std::optional<GainsVerification>> verification =
          std::async(std::launch::async, [&sim = std::as_const(*simulation), gains = hooks.gains] {
            setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);  // this thread only (Linux)
            return verify_gains(sim, gains);
          });
      simulation->run(options, [&streams] { streams.drain(); });
      streams.finish();
      record = make_run_record(*simulation, verification.get(), options.command_line);
      record.files = streams.files();
      series.emplace(streams.take_report_series());
    }
    simulation.reset();
    if (hooks.before_commit) hooks.before_commit(tmp.string(), record);
    if (!scenario.resolved_yaml.empty()) {
      write_file_atomically((tmp / "scenario.yaml").string(), scenario.resolved_yaml);
      record.files.emplace_back("scenario.yaml");
    }
    if (options.write_report) {
      record.files.emplace_back("report.html");
      record.files.emplace_back("report.md");
      write_report(record, *series, tmp.string());
    }
    if (scenario.outputs.mat) record.files.emplace_back("results.mat");
    record.files.emplace_back("summary.json");
    write_summary_json(record, (tmp / "summary.json").string());
    // After summary.json, from the committed CSVs and the same summary (outputs/mat_writer.h).
    if (scenario.outputs.mat) write_results_mat(tmp.string(), to_json(record));

    // 4. The commit (docs/outputs.md): at every moment a complete folder is at out, or at old
    // with nothing at out (then the next run puts it back, step 3).
    auto step = [&](int k) {
      if (hooks.commit_step) hooks.commit_step(k);
      if (options.kill_at_commit_step == k) std::raise(SIGKILL);
    };
    // The folder at out may have changed while the run went (a file of the user's put into it, a
    // folder made where there was none): checked again, so that nothing of theirs is replaced.
    // What is there now is replaced only if --force could replace it (with or without --force:
    // `live` makes out early, marked, when it is new).
    auto changed_meanwhile = [&](const OutputExistsError& e) {
      return OutputExistsError(std::string(e.what()) + " (found when the run had finished: its results were not written)");
    };
    step(1);
    try {
      check_replaceable(out, true, "", hooks.campaign_run);
    } catch (const OutputExistsError& e) {
      throw changed_meanwhile(e);
    }
    const bool replacing = fs::exists(status_of(out));
    if (replacing) rename_or_throw(out, old);
    step(2);
    std::error_code ec;
    fs::rename(tmp, out, ec);
    if (ec) {
      if (replacing) fs::rename(old, out, ec);
      throw WriteError("cannot rename " + tmp.string() + " to " + out.string() + ": " + ec.message());
    }
    step(3);
    if (replacing) {
      // Once more right before the removal (a shell whose working folder was out writes into old
      // now): anything of the user's there puts the old folder back, whole, and the new one goes.
      const std::vector<std::string> foreign = foreign_entries(old, ec);
      if (ec || !foreign.empty()) {
        rename_or_throw(out, tmp);  // a kill between these two renames: the next run restores old
        rename_or_throw(old, out);
        if (ec) throw WriteError("cannot read the output folder " + old.string() + ": " + ec.message());
        throw changed_meanwhile(holds_foreign(out, foreign, hooks.campaign_run));
      }
      fs::remove_all(old, ec);  // a failure leaves garbage the next run removes
    }
    step(4);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  record.out_dir = out.string();
  record.report_html = options.write_report ? (out / "report.html").string() : std::string();
  return record;
}

}  // namespace railcosim::outputs
