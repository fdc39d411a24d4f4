#include "live/live_scenario.h"

#include <charconv>

#include "scenarios/scenario_loader.h"

namespace railcosim::live {
namespace {

// The shortest text that reads back as the same double (std::to_chars): --duration 2 is "2".
std::string shortest(double v) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return std::string(text, ec == std::errc() ? end : text);
}

}  // namespace

LiveScenario load_live_scenario(const std::string& path, const std::vector<std::string>& overrides,
                                std::optional<double> duration_s, std::optional<std::uint32_t> external) {
  std::vector<scenarios::OptionOverride> options;
  if (duration_s) {
    const std::string d = shortest(*duration_s);
    options.push_back({"simulation.duration=" + d, "--duration " + d});
  }
  LiveScenario out{scenarios::load_scenario(path, overrides, options), {}};
  if (external && out.scenario.controller.hold != "sampled") {
    // Read again with the hold set (rather than changed after validation), so that it is checked
    // and in scenario.yaml.
    options.push_back({"controller.hold=sampled", "--external " + std::to_string(*external)});
    out.scenario = scenarios::load_scenario(path, overrides, options);
    out.notes.push_back("controller.hold set to sampled: an external controller answers at sampling instants");
  }
  return out;
}

}  // namespace railcosim::live
