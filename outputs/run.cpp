#include "outputs/run.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <filesystem>
#include <memory>
#include <optional>

#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/run_streams.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {

RunRecord run_scenario(const scenarios::Scenario& scenario, const scenarios::RunOptions& options,
                       const RunHooks& hooks) {
  namespace fs = std::filesystem;
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  fs::path out = fs::path(options.out_dir).lexically_normal();
  // "results/run/" names the folder "run": without this its filename would be empty.
  if (!out.has_filename() && out.has_parent_path()) out = out.parent_path();
  if (fs::exists(out) && !options.force) {
    throw OutputExistsError("output folder " + out.string() + " already exists; use --force to replace it");
  }
  // Owned through a pointer so that it is gone (with its tables and network) before the report
  // and summary.json are written: a large fleet's peak memory is then the larger of the two.
  auto simulation = std::make_unique<scenarios::Simulation>(scenario, options.seed.value_or(scenario.simulation.seed),
                                                            hooks.gains);

  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path tmp = parent / ("." + out.filename().string() + ".partial");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  RunRecord record;
  std::optional<ReportSeries> series;  // the report's plots, kept after the simulation is gone
  try {
    fs::create_directory(tmp);
    {
      // The CSV files stream into tmp while the run goes (their temporary names are removed by
      // the streams if anything throws).
      RunStreams streams(*simulation, tmp.string());
      streams.set_series_observer(hooks.series_observer);
      simulation->run(options, [&streams] { streams.drain(); });
      streams.finish();
      record = make_run_record(*simulation, options.command_line);
      record.files = streams.files();
      series.emplace(streams.take_report_series());
    }
    simulation.reset();
    if (!scenario.resolved_yaml.empty()) {
      write_file_atomically((tmp / "scenario.yaml").string(), scenario.resolved_yaml);
      record.files.emplace_back("scenario.yaml");
    }
    if (options.write_report) {
      record.files.emplace_back("report.html");
      record.files.emplace_back("report.md");
      write_report(record, *series, tmp.string());
    }
    record.files.emplace_back("summary.json");
    write_summary_json(record, (tmp / "summary.json").string());
    const fs::path old = parent / ("." + out.filename().string() + ".old");
    fs::remove_all(old, ec);
    if (fs::exists(out)) fs::rename(out, old);
    fs::rename(tmp, out);
    fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  record.out_dir = out.string();
  record.report_html = options.write_report ? (out / "report.html").string() : std::string();
  return record;
}

}  // namespace railcosim::outputs
