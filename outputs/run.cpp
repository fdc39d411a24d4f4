#include "outputs/run.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <filesystem>

#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {

RunResult run_scenario(const scenarios::Scenario& scenario, const scenarios::RunOptions& options) {
  namespace fs = std::filesystem;
  if (options.out_dir.empty()) throw std::invalid_argument("no output folder given");
  fs::path out = fs::path(options.out_dir).lexically_normal();
  // "results/run/" names the folder "run": without this its filename would be empty.
  if (!out.has_filename() && out.has_parent_path()) out = out.parent_path();
  if (fs::exists(out) && !options.force) {
    throw OutputExistsError("output folder " + out.string() + " already exists; use --force to replace it");
  }
  scenarios::Simulation simulation(scenario, options.seed.value_or(scenario.simulation.seed));
  simulation.run(options);

  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path tmp = parent / ("." + out.filename().string() + ".partial");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    fs::create_directory(tmp);
    write_outputs(simulation, tmp.string());
    if (options.write_report) write_report(tmp.string());
    const fs::path old = parent / ("." + out.filename().string() + ".old");
    fs::remove_all(old, ec);
    if (fs::exists(out)) fs::rename(out, old);
    fs::rename(tmp, out);
    fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  RunResult r;
  r.out_dir = out.string();
  r.report_html = options.write_report ? (out / "report.html").string() : std::string();
  r.diverged = simulation.summary().diverged;
  r.wall_time_s = simulation.wall_time_s();
  return r;
}

}  // namespace railcosim::outputs
