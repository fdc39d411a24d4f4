#pragma once
// One complete run: simulate, write the outputs and the report to a temporary sibling folder,
// then rename it to RunOptions::out_dir. A run that fails (exception from the models or the
// writers) removes the temporary folder: no half-written output is ever left behind.
#include <stdexcept>
#include <string>

#include "scenarios/run_options.h"
#include "scenarios/scenario.h"

namespace railcosim::outputs {

// out_dir exists and RunOptions::force is not set. Thrown before anything runs.
class OutputExistsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunResult {
  std::string out_dir;
  std::string report_html;  // empty if no report was written
  bool diverged = false;
  double wall_time_s = 0.0;
};

RunResult run_scenario(const scenarios::Scenario& scenario, const scenarios::RunOptions& options);

}  // namespace railcosim::outputs
