// railcosim — the command line. Maps options onto scenarios::RunOptions; all work is in the libraries.
//
// EXIT STATUS
//   0  success
//   1  the run (or gain synthesis, or report) failed, or an output could not be written (disk
//      full, file size limit, unwritable --out: the message names the path and the reason; the
//      previous output folder is unchanged), or merge found a run recorded with different
//      results in two folders (merge_databases throws a plain std::runtime_error)
//   2  invalid input or usage: a scenario error (file:line:col: error: ...), a bad option, a
//      damaged run folder given to `report` (FILE:LINE: error: ...), merge folders that differ
//      (another campaign, a run kept with different files)
//   3  the output folder exists (use --force), is not a folder railcosim wrote (--force replaces
//      only those), holds files or folders railcosim does not write, is a campaign's run folder
//      (under DIR/runs/ of a campaign), is not a campaign folder, or is in use by another
//      railcosim process; the folder of `report --figures` holds files --figures did not write
#include <memory>
#include <CLI/CLI.hpp>

#include <charconv>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#ifdef RAILCOSIM_HAVE_MPI
#include <filesystem>
#include <system_error>

#include "campaigns/mpi_campaign.h"
#include "campaigns/mpi_transport.h"
#endif

#include "campaign_command.h"
#include "live_command.h"
#include "live/key_ring.h"
#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/results_db.h"
#include "core/scheduler.h"
#include "outputs/csv_reader.h"
#include "outputs/gains_json.h"
#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/report_figures.h"
#include "outputs/run.h"
#include "outputs/run_record.h"
#include "outputs/run_result_text.h"
#include "scenarios/parameter_docs.h"
#include "scenarios/platoons.h"
#include "scenarios/run_estimate.h"
#include "scenarios/run_options.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"
#include "scenarios/validation_error.h"
#include "synthesis/gain_synthesis.h"

namespace {

constexpr int kOk = 0, kRunFailed = 1, kInvalid = 2, kOutputExists = 3;

const char* const kExitCodes =
    "Exit status: 0 success; 1 the run, gain synthesis or report failed, or an output could not be written (disk "
    "full, file size limit, unwritable --out; the previous output folder is kept), or merge found a run recorded "
    "with different results in two folders; 2 invalid scenario, campaign or "
    "usage, a damaged run or campaign folder given to report or merge (FILE:LINE: error), a campaign folder "
    "recorded with another campaign file, or merge folders of different campaigns or with a run kept with different "
    "files; 3 output folder exists (use --force), is not a folder railcosim run wrote "
    "(--force replaces only those) or holds files railcosim does not write, is a campaign's run folder (under its runs/), is not a campaign folder (its campaign.sqlite not a campaign database, damaged "
    "or a symbolic link included), or is in use by another railcosim process, or the folder of report "
    "--figures holds files --figures did not write.";

int do_validate(const std::string& path, const std::vector<std::string>& overrides,
                const std::vector<railcosim::scenarios::OptionOverride>& options,
                const railcosim::scenarios::RunBudget& budget) {
  const auto s = railcosim::scenarios::load_scenario(path, overrides, options);
  const railcosim::scenarios::RunEstimate estimate = railcosim::scenarios::estimate_run(s);
  std::cout << estimate.to_text();
  railcosim::scenarios::check_run_budget(s, estimate, budget);
  // As the run counts them: the followers of every platoon, and an attack on a platoon or a line
  // section as one interval per element it denies.
  const std::size_t platoons = railcosim::scenarios::platoon_count(s);
  std::size_t attack_intervals = 0;
  for (const railcosim::scenarios::Interval& i : railcosim::scenarios::make_intervals(s)) attack_intervals += !i.failure;
  std::cout << path << ": ok (" << railcosim::scenarios::total_trains(s) - platoons << " followers";
  if (!s.platoons.empty()) std::cout << " in " << platoons << " platoons";
  std::cout << ", " << s.simulation.duration_s << " s, " << attack_intervals << " attack interval(s), "
            << s.timeline.size() << " timeline action(s), seed " << s.simulation.seed << ")\n";
  return kOk;
}

// --max-output-size / --max-memory: a byte size with an optional k, M, G, T suffix (powers of 1024).
std::string check_byte_size(const std::string& text) {
  return railcosim::scenarios::parse_byte_size(text) ? std::string()
                                                     : "'" + text + "' is not a size; expected e.g. 500M, 2G or 4294967296";
}

// A path (or number) given as '' (an empty string) is a usage error naming the option, at
// parsing: CLI11 takes it as a value, and the command went on without it (run --figures '',
// live --keys '' or --external '', params --update '') or failed later with a message naming no
// option (--out '': exit 1).
CLI::Validator not_empty(const char* expected) {
  return CLI::Validator(
      [expected](std::string& text) { return text.empty() ? std::string("an empty value; expected ") + expected : std::string(); },
      "");
}
const CLI::Validator kFilePath = not_empty("a file path");
const CLI::Validator kFolderPath = not_empty("a folder path");

void print_matrix(const char* name, const Eigen::MatrixXd& m) {
  std::cout << name << " = [";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) std::cout << (j ? " " : "") << m(i, j);
    if (i + 1 < m.rows()) std::cout << "; ";
  }
  std::cout << "]\n";
}

int do_gains(const std::string& path, const std::vector<std::string>& overrides, bool json) {
  using namespace railcosim;
  const scenarios::Scenario s = scenarios::load_scenario(path, overrides);
  if (json) {
    bool feasible = true;
    std::cout << outputs::gains_json(s, feasible).dump(2) << "\n";
    return feasible ? kOk : kRunFailed;
  }
  const synthesis::GainProblem problem = scenarios::make_gain_problem(s);
  std::cout << "== Theorem 2, LMIs (51)-(52) as printed\n" << synthesis::theorem2(problem).to_text() << "\n";
  Eigen::MatrixXd L(2, 1), K(1, 2);
  L << s.gains.l[0], s.gains.l[1];
  K << s.gains.k[0], s.gains.k[1];
  // The design search runs for every scenario: it shows what the corrected Theorem 1 can certify
  // with the scenario's data, whatever gains the scenario gives.
  const synthesis::SynthesisResult r = synthesis::synthesize(problem, scenarios::make_synthesis_options(s));
  if (s.gains.synthesize) {
    std::cout << "== synthesis (gains: synthesize): the best certified design\n" << r.to_text() << "\n";
    if (!r.feasible) return kRunFailed;
    L = r.L;
    K = r.K;
  } else {
    std::cout << "== design search (what `gains: synthesize` would choose; the scenario gives its gains)\n"
              << r.to_text(false) << "\n";
  }
  std::cout << "== gains the run uses\n";
  print_matrix("L", L);
  print_matrix("K", K);
  std::cout << "\n== their certificate: corrected Theorem 1 with free Young weights, trade-off (29)/(30)/(31)\n"
            << (s.gains.synthesize ? r.certificate : synthesis::certify(problem, L, K, scenarios::make_synthesis_options(s))).to_text();
  std::cout << "\n== check against Theorem 1 (the scenario's scalars)\n" << synthesis::verify(problem, L, K).to_text() << "\n";
  return kOk;
}

int do_figures(const std::string& dir, const std::string& out_dir);

int do_run(const std::string& path, const std::vector<std::string>& overrides,
           const std::vector<railcosim::scenarios::OptionOverride>& option_overrides,
           railcosim::scenarios::RunOptions options, const railcosim::scenarios::RunBudget& budget,
           const std::string& figures_dir) {
  using namespace railcosim;
  const scenarios::Scenario s = scenarios::load_scenario(path, overrides, option_overrides);
  scenarios::check_run_budget(s, scenarios::estimate_run(s, options.slice_s, options.slice_rows, options.write_report), budget);  // before anything is written
  if (!figures_dir.empty()) outputs::check_figures_folder(figures_dir, options.out_dir);  // before the run, not after
  // Whether a progress line is open on stderr (an error message must start on a line of its own).
  auto progress_open = std::make_shared<bool>(false);
  if (s.simulation.duration_s >= 10.0) {
    options.progress_interval_s = s.simulation.duration_s / 20.0;
    // Progress only for runs that take a while (more than a second of wall time).
    const auto started = std::chrono::steady_clock::now();
    options.progress = [started, shown = false, progress_open](double now, double total) mutable {
      if (!shown && std::chrono::steady_clock::now() - started < std::chrono::seconds(1)) return;
      shown = true;
      std::fprintf(stderr, "\rrailcosim: %6.1f / %.1f s simulated", now, total);
      *progress_open = now < total;
      if (now >= total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }
  const outputs::RunRecord r = [&] {
    try {
      return outputs::run_scenario(s, options);
    } catch (...) {
      if (*progress_open) std::fputc('\n', stderr);  // end the progress line before the message
      throw;
    }
  }();
  // The run succeeded (exit 0), but the reader must know: also in summary.json and the report.
  for (const outputs::Warning& w : r.warnings) std::cerr << "railcosim: warning: " << w.code << ": " << w.message << "\n";
  std::cout << outputs::run_result_text(r);
  // Only what is in the folder: outputs.files and --no-report leave some files out.
  std::cout << "results: " << r.out_dir << "/ (";
  for (std::size_t i = 0; i < r.files.size(); ++i) std::cout << (i ? ", " : "") << r.files[i];
  std::cout << ")\n";
  if (!r.report_html.empty()) std::cout << "report:  " << r.report_html << "\n";
  return figures_dir.empty() ? kOk : do_figures(r.out_dir, figures_dir);
}

// `report DIR --figures OUT`: the plots as files (outputs/report_figures.h); report.html stays as it is.
int do_figures(const std::string& dir, const std::string& out_dir) {
  if (railcosim::campaigns::is_campaign_folder(dir)) {
    std::cerr << "railcosim: " << dir << " is a campaign folder; --figures needs a folder written by `railcosim run`\n";
    return kInvalid;
  }
  const railcosim::outputs::FigureFiles f = railcosim::outputs::write_figures(dir, out_dir);
  for (const std::string& path : f.written) std::cout << "figure:  " << path << "\n";
  if (!f.note.empty()) std::cout << "note:    " << f.note << "\n";
  return kOk;
}

int do_report(const std::string& dir) {
  if (railcosim::campaigns::is_campaign_folder(dir)) return railcosim::cli::do_campaign_report(dir);
  railcosim::outputs::write_report(dir);  // first: a folder that is not a run folder is refused as such
  const railcosim::outputs::RunRecord r = railcosim::outputs::read_run_record(dir);
  for (const auto& w : r.warnings) std::cerr << "railcosim: warning: " << w.code << ": " << w.message << "\n";
  std::cout << "report:  " << dir << "/report.html (and report.md)\n";
  return kOk;
}

// `railcosim params`: the declared parameters (scenarios/parameter_docs.h). --update FILE rewrites
// the marked tables of a Markdown file (docs/scenarios.md): written whole and renamed.
int do_params(const std::string& update_file) {
  if (update_file.empty()) {
    std::cout << railcosim::scenarios::parameter_tables_markdown();
    return kOk;
  }
  std::ifstream in(update_file, std::ios::binary);
  if (!in) {
    std::cerr << "railcosim: cannot read " << update_file << "\n";
    return kInvalid;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    std::cerr << "railcosim: cannot read " << update_file << "\n";
    return kInvalid;
  }
  const std::vector<std::string> problems = railcosim::scenarios::parameter_marker_problems(text.str());
  for (const std::string& p : problems) std::cerr << update_file << ":" << p << "\n";
  if (!problems.empty()) return kInvalid;  // nothing written
  const std::string updated = railcosim::scenarios::update_parameter_tables(text.str());
  if (updated != text.str()) {
    // Through a symbolic link to its file, written whole with the document's permissions (set
    // on the temporary) and renamed last: a failure leaves the document as it was.
    const std::filesystem::path target = std::filesystem::canonical(update_file);
    const std::filesystem::perms mode = std::filesystem::status(target).permissions();
    railcosim::outputs::write_file_atomically(target.string(), updated, mode);
  }
  std::cout << update_file << (updated == text.str() ? ": up to date\n" : ": tables updated\n");
  return kOk;
}

#ifdef RAILCOSIM_HAVE_MPI
// librailcosim_mpi.so in the folder of this program (/proc/self/exe: the file, not argv[0]).
std::string mpi_module_path() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return RAILCOSIM_MPI_MODULE;  // dlopen's own search then, and its message if absent
  return (self.parent_path() / RAILCOSIM_MPI_MODULE).string();
}

// `campaign --mpi`: MPI (opened from librailcosim_mpi.so, so that no other command loads it)
// lives from here to the end of the campaign. Rank 0's errors go to main's handlers (one
// message, the usual exit status); a worker whose rank 0 could not start exits quietly with
// rank 0's status (rank 0 says why); any other worker failure aborts the job rather than leave
// rank 0 waiting for a result that never comes.
int run_under_mpi(const railcosim::cli::CampaignArgs& args, int argc, char** argv) {
  std::unique_ptr<railcosim::campaigns::MpiTransport> mpi;
  try {
    mpi = railcosim::campaigns::open_mpi_transport(mpi_module_path(), argc, argv);
  } catch (const railcosim::campaigns::MpiModuleError& e) {
    std::cerr << "railcosim: --mpi: " << e.what() << "\n";
    return kInvalid;  // as a railcosim built without MPI
  }
  const bool root = mpi->rank() == 0;
  std::exception_ptr error;
  int code = kOk;
  try {
    code = railcosim::cli::do_campaign(args, argc, argv, mpi.get());
  } catch (const railcosim::campaigns::MpiWorkerAbort& e) {
    code = e.exit_status();
  } catch (const std::exception& e) {
    if (!root) {
      std::cerr << "railcosim: MPI rank " << mpi->rank() << " failed: " << e.what() << "\n";
      mpi->abort(kRunFailed);
    }
    error = std::current_exception();
  }
  mpi.reset();  // MPI_Finalize
  if (error) std::rethrow_exception(error);
  return code;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) must be a write error with a message (EFBIG), not a kill by
  // SIGXFSZ that leaves a temporary folder behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"railcosim: discrete-event co-simulation of high-speed-train consensus control over GSM-R/RBC "
               "under DoS attack"};
  app.footer(kExitCodes);
  // The same version as summary.json's railcosim_version (git describe of the source tree).
  app.set_version_flag("--version", std::string("railcosim ") + railcosim::outputs::railcosim_version(),
                       "print the version (git describe of the source tree it was built from) and exit");
  app.require_subcommand(1);

  std::string scenario, out_dir, report_dir, figures_dir, run_figures_dir, params_update;
  std::vector<std::string> overrides;
  const char* const set_help =
      "override one scenario key after base: (repeatable), e.g. --set amets.rho_max=0.2 --set attacks[0].end=40; "
      "checked like the file";
  bool force = false, no_report = false, gains_json = false;
  std::string seed;
  std::string max_output = std::to_string(railcosim::scenarios::kDefaultMaxOutputBytes >> 30) + "G";
  std::string max_memory = std::to_string(railcosim::scenarios::kDefaultMaxMemoryBytes >> 30) + "G";
  const char* const max_output_help =
      "refuse a run whose estimated output exceeds this (e.g. 500M, 2G; default 4G; docs/scenarios.md \"Run size\")";
  const char* const max_memory_help = "refuse a run whose estimated peak memory exceeds this (default 8G)";

  auto* run = app.add_subcommand("run", "Validate and run a scenario; write the results and the report to --out");
  run->add_option("SCENARIO", scenario, "scenario file (.yaml)")->required()->check(kFilePath);
  run->add_option("--out,-o", out_dir, "output folder (must not exist unless --force)")->required()->check(kFolderPath);
  run->add_flag("--force,-f", force, "replace an existing output folder");
  // --seed N is --set simulation.seed=N, given last: one reader, one range, one message for the
  // file, --set and --seed (CLI11's own conversion read 017 as octal 15 and refused 08).
  const char* const seed_help =
      "the seed: --set simulation.seed=N, applied after every --set and checked like it (decimal, 0 to 2^63 - 1)";
  auto* seed_opt = run->add_option("--seed", seed, seed_help)->type_name("N");
  run->add_flag("--no-report", no_report, "do not write report.html / report.md");
  run->add_option("--figures", run_figures_dir,
                  "also write the run's plots as figure files (as `report DIR --figures`) into this folder: new, "
                  "empty, or one --figures wrote (or a symbolic link to such a folder); checked before the run")
      ->check(kFolderPath);
  run->add_option("--set", overrides, set_help)->allow_extra_args(false);
  run->add_option("--max-output-size", max_output, max_output_help)->check(check_byte_size);
  run->add_option("--max-memory", max_memory, max_memory_help)->check(check_byte_size);
  run->footer(kExitCodes);

  railcosim::cli::LiveArgs live_args;
  auto* live = app.add_subcommand("live", "Run a scenario as a live co-simulation: every node a UDP endpoint on "
                                          "127.0.0.1, paced to the wall clock (docs/live.md)");
  live->add_option("SCENARIO", live_args.scenario, "scenario file (.yaml)")->required()->check(kFilePath);
  live->add_option("--out,-o", live_args.out_dir, "output folder (must not exist unless --force); DIR/endpoints.json "
                                                  "appears as soon as the sockets are bound")
      ->required()
      ->check(kFolderPath);
  live->add_flag("--force,-f", live_args.force, "replace an existing output folder");
  live->add_option("--speed", live_args.speed,
                   "simulated seconds per wall-clock second (default 1: real time); the run may take at most 1e7 s "
                   "of wall-clock time (duration / speed)")
      ->check(CLI::Validator(railcosim::cli::check_speed_text, "X in [0.001, 1e9]"));
  live->add_option("--duration", live_args.duration_s,
                   "simulated seconds to run: --set simulation.duration=T, checked like it (default: the scenario's)")
      ->check(CLI::Validator(railcosim::cli::check_duration_text, ""));
  live->add_option("--keys", live_args.keys, "key file (NAME HEX per line, mode 0600; default: generate DIR/live.keys)")
      ->check(kFilePath);
  live->add_option("--external", live_args.external,
                   "hand this follower's controller to an external process over UDP, in lock step (sets "
                   "controller.hold: sampled; tools/examples/external_controller.py)")
      ->check(not_empty("a follower number"));
  live->add_flag("--no-report", live_args.no_report, "do not write report.html / report.md");
  live->add_option("--set", live_args.overrides, set_help)->allow_extra_args(false);
  live->footer(kExitCodes);

  auto* validate = app.add_subcommand("validate", "Check a scenario strictly without running it; writes nothing");
  validate->add_option("SCENARIO", scenario, "scenario file (.yaml)")->required()->check(kFilePath);
  validate->add_option("--set", overrides, set_help)->allow_extra_args(false);
  auto* validate_seed_opt = validate->add_option("--seed", seed, seed_help)->type_name("N");
  validate->add_option("--max-output-size", max_output, max_output_help)->check(check_byte_size);
  validate->add_option("--max-memory", max_memory, max_memory_help)->check(check_byte_size);
  validate->footer(kExitCodes);

  auto* gains = app.add_subcommand("gains", "Solve the LMIs of Theorem 2, synthesise if asked, print the gains and their check");
  gains->add_option("SCENARIO", scenario, "scenario file (.yaml)")->required()->check(kFilePath);
  gains->add_option("--set", overrides, set_help)->allow_extra_args(false);
  gains->add_flag("--json", gains_json, "print the results as one JSON document (keys: docs/model.md, 3.4)");
  gains->footer(kExitCodes);

  railcosim::cli::CampaignArgs campaign_args;
  auto* campaign = app.add_subcommand("campaign",
      "Run a campaign file (sweeps, replicates, Monte Carlo; docs/campaigns.md) into --out, resuming what is there");
  campaign->add_option("CAMPAIGN", campaign_args.file, "campaign file (.yaml)")->required()->check(kFilePath);
  campaign->add_option("--out,-o", campaign_args.out_dir,
                       "campaign folder: new, or this campaign's (resumes; runs already recorded are kept)")
      ->required()
      ->check(kFolderPath);
  campaign->add_option("-j,--jobs", campaign_args.jobs, "runs in parallel (threads)")->check(CLI::Range(1u, 1024u));
  std::string shard;
  auto* shard_opt = campaign->add_option("--shard", shard, "i/n: run only the i-th of n deterministic shares (job arrays; "
                                                       "combine the folders with `railcosim merge`)");
  campaign->add_flag("--mpi", campaign_args.mpi, "under mpirun: rank 0 records, the other ranks run");
  campaign->add_flag("--dry-run", campaign_args.dry_run, "check the campaign file and print the number of runs; writes nothing");
  campaign->footer(kExitCodes);

  std::string merge_out;
  std::vector<std::string> merge_inputs;
  auto* merge = app.add_subcommand("merge", "Combine campaign folders (shards of one campaign) into a new folder");
  merge->add_option("OUT", merge_out, "the new campaign folder")->required()->check(kFolderPath);
  merge->add_option("DIR", merge_inputs, "campaign folders of the same campaign")->required()->check(kFolderPath);
  merge->footer(kExitCodes);

  auto* report = app.add_subcommand("report", "Write report.html and report.md for a finished run folder (or the "
                                              "report, summary.json and runs.csv of a campaign folder); with "
                                              "--figures, the run's plots as files instead");
  report->add_option("DIR", report_dir, "a folder written by `railcosim run` or `railcosim campaign`")
      ->required()
      ->check(kFolderPath);
  auto* figures_opt = report->add_option("--figures", figures_dir,
                     "instead of the report, write every plot of a run folder as an SVG file (and PDF and PNG "
                     "with rsvg-convert) into this folder: new, empty, or one --figures wrote (its figures are "
                     "replaced), or a symbolic link to such a folder; report.html is not rewritten")
                         ->type_name("OUT")
                         ->check(kFolderPath);
  report->footer(kExitCodes);

  auto* params = app.add_subcommand("params", "Print every declared scenario parameter (key, unit, default, range) as Markdown");
  bool markdown = true;  // the only format so far; the flag keeps `params --markdown` stable
  params->add_flag("--markdown", markdown, "Markdown tables (the default)");
  params->add_option("--update", params_update, "rewrite the marked tables of this Markdown file (docs/scenarios.md)")
      ->check(kFilePath);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kInvalid;
  }

  const railcosim::scenarios::RunBudget budget{*railcosim::scenarios::parse_byte_size(max_output),
                                               *railcosim::scenarios::parse_byte_size(max_memory)};
  try {
    if (*params) return do_params(params_update);
    // --seed N: simulation.seed=N, as a --set whose messages name the option.
    std::vector<railcosim::scenarios::OptionOverride> option_overrides;
    if (*seed_opt || *validate_seed_opt) option_overrides.push_back({"simulation.seed=" + seed, "--seed " + seed});
    if (*validate) return do_validate(scenario, overrides, option_overrides, budget);
    if (*gains) return do_gains(scenario, overrides, gains_json);
    if (*report) return *figures_opt ? do_figures(report_dir, figures_dir) : do_report(report_dir);
    if (*merge) return railcosim::cli::do_merge(merge_out, merge_inputs);
    if (*campaign) {
      if (*shard_opt) campaign_args.shard = shard;  // given, even as '' (not the whole campaign)
#ifdef RAILCOSIM_HAVE_MPI
      if (campaign_args.mpi) return run_under_mpi(campaign_args, argc, argv);
#endif
      return railcosim::cli::do_campaign(campaign_args, argc, argv);
    }
    if (*live) return railcosim::cli::do_live(live_args, argc, argv);
    railcosim::scenarios::RunOptions options;
    options.out_dir = out_dir;
    options.force = force;
    options.write_report = !no_report;
    options.command_line.assign(argv, argv + argc);  // recorded in summary.json
    // The seed in the scenario, not beside it: the run folder's scenario.yaml then reruns the run.
    return do_run(scenario, overrides, option_overrides, options, budget, run_figures_dir);
  } catch (const railcosim::scenarios::ValidationError& e) {
    std::cerr << e.what() << "\n";
    return kInvalid;
  } catch (const railcosim::cli::UsageError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kInvalid;
  } catch (const railcosim::live::KeyFileError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kInvalid;
  } catch (const railcosim::scenarios::RunTooLargeError& e) {
    std::cerr << e.what() << "\n";
    return kInvalid;
  } catch (const railcosim::campaigns::CampaignMismatchError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kInvalid;
  } catch (const railcosim::campaigns::NotACampaignFolderError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kOutputExists;
  } catch (const railcosim::campaigns::CampaignBusyError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kOutputExists;
  } catch (const railcosim::outputs::OutputExistsError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kOutputExists;
  } catch (const railcosim::outputs::RunBusyError& e) {
    std::cerr << "railcosim: " << e.what() << "\n";
    return kOutputExists;
  } catch (const railcosim::outputs::WriteError& e) {
    std::cerr << "railcosim: " << e.what();
    if (*run || *live) std::cerr << "; nothing written, " << (*live ? live_args.out_dir : out_dir) << " is unchanged";
    std::cerr << "\n";
    return kRunFailed;
  } catch (const railcosim::core::EventError& e) {
    std::string cause;
    try {
      std::rethrow_if_nested(e);
    } catch (const std::exception& inner) {
      cause = inner.what();
    }
    std::cerr << "railcosim: run failed: " << e.what() << (cause.empty() ? "" : ": ") << cause << "; no output written\n";
    return kRunFailed;
  } catch (const railcosim::outputs::DamagedInputError& e) {
    std::cerr << e.what() << "\n";  // file:line: error: ... (CsvError included)
    return kInvalid;
  } catch (const std::exception& e) {
    std::cerr << "railcosim: failed: " << e.what() << "\n";
    return kRunFailed;
  }
}
