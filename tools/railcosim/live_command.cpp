#include "live_command.h"

#include <signal.h>

#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

#include "live/live_run.h"
#include "live/live_scenario.h"
#include "live/pacer.h"
#include "outputs/run_result_text.h"

namespace railcosim::cli {
namespace {

// The stop signals: SIGINT and SIGTERM, unless the process was started with one ignored (a
// background job of a non-interactive shell, nohup): that stays ignored.
std::vector<int> stop_signals() {
  std::vector<int> out;
  for (int signal : {SIGINT, SIGTERM}) {
    struct sigaction now {};
    if (::sigaction(signal, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
    out.push_back(signal);
  }
  return out;
}

// Ends the process by `signal`, as an interrupted program should (its shell sees 128 + signal and
// stops a loop or script).
[[noreturn]] void end_by(int signal) {
  std::cout.flush();
  std::fflush(nullptr);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
  std::_Exit(128 + signal);  // if it did not end the process (blocked)
}

// The whole text as a double (std::from_chars: no locale, no hex, no trailing bytes).
std::optional<double> number(const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace

std::string check_speed_text(const std::string& text) {
  const std::optional<double> v = number(text);
  if (v && *v >= live::kMinSpeed && *v <= live::kMaxSpeed) return {};
  return text + " is not a number in " + live::kSpeedRange;
}

std::string check_duration_text(const std::string& text) { return number(text) ? "" : text + " is not a number"; }

int do_live(const LiveArgs& args, int argc, char** argv) {
  // --duration and the hold of --external are applied like --set, before validation.
  const std::optional<std::uint32_t> external = args.external ? std::optional<std::uint32_t>(*args.external) : std::nullopt;
  live::LiveScenario ls = live::load_live_scenario(args.scenario, args.overrides, args.duration_s, external);
  scenarios::Scenario& s = ls.scenario;
  scenarios::RunOptions options;
  options.out_dir = args.out_dir;
  options.force = args.force;
  options.write_report = !args.no_report;
  options.command_line.assign(argv, argv + argc);
  live::LiveOptions lo;
  lo.speed = args.speed;
  lo.notes = ls.notes;
  lo.keys_path = args.keys;
  if (args.external) lo.external = *args.external;
  if (args.external && (*args.external < 1 || *args.external > s.followers.size())) {
    std::cerr << "railcosim: --external " << *args.external << ": no such follower (the scenario has 1.."
              << s.followers.size() << ")\n";
    return 2;
  }
  // The wall-clock time the run would take, now that the duration is known (before the run is announced).
  if (const std::string p = live::speed_problem(args.speed, s.simulation.duration_s); !p.empty()) throw UsageError(p);
  std::fprintf(stderr, "railcosim: live run of %s at speed %g (%g s simulated)\n", args.scenario.c_str(), args.speed,
               s.simulation.duration_s);
  lo.on_endpoints = [](const std::string& path) { std::fprintf(stderr, "railcosim: endpoints: %s\n", path.c_str()); };
  lo.stop_signals = stop_signals();
  const live::LiveResult r = [&] {
    try {
      return live::run_live(std::move(s), options, lo);
    } catch (const std::invalid_argument& e) {
      // A key file without a key for some endpoint, a bad option: the input, not the run (exit 2).
      throw UsageError(e.what());
    } catch (const live::Interrupted& e) {
      std::cerr << "railcosim: " << e.what() << ": the run stopped; nothing written, " << args.out_dir
                << (std::filesystem::exists(args.out_dir) ? " is unchanged" : " not created") << "\n";
      end_by(e.signal());
    }
  }();
  for (const outputs::Warning& w : r.record.warnings) std::cerr << "railcosim: warning: " << w.code << ": " << w.message << "\n";
  std::cout << outputs::run_result_text(r.record);
  const nlohmann::json& j = r.live;
  std::uint64_t late = 0, missing = 0, rejected = 0, accepted = 0;
  for (const auto& e : j["endpoints"]) {
    accepted += e["accepted"].get<std::uint64_t>();
    rejected += e["rejected_total"].get<std::uint64_t>();
    if (e.contains("late")) {
      late += e["late"].get<std::uint64_t>();
      missing += e["missing"].get<std::uint64_t>();
    }
  }
  std::cout << "live:    " << accepted << " datagrams accepted, " << rejected << " rejected, " << late << " late, "
            << missing << " missing; pacing lag p99 " << j["pacing"]["lag_s"]["p99"].get<double>() * 1e3 << " ms, max "
            << j["pacing"]["lag_s"]["max"].get<double>() * 1e3 << " ms, " << j["pacing"]["overruns"].get<std::uint64_t>()
            << " overruns";
  if (!j["external"].is_null()) {
    std::cout << "; external controller: " << j["external"]["requests"].get<std::uint64_t>() << " requests, "
              << j["external"]["missed_deadlines"].get<std::uint64_t>() << " missed deadlines";
  }
  std::cout << "\n";
  std::cout << "results: " << r.record.out_dir << "/ (";
  for (std::size_t i = 0; i < r.record.files.size(); ++i) std::cout << (i ? ", " : "") << r.record.files[i];
  std::cout << ")\n";
  if (r.signal_after_end != 0) {
    std::cerr << "railcosim: " << live::signal_name(r.signal_after_end)
              << " came after the end of the run, while its outputs were written: " << r.record.out_dir
              << " is complete\n";
    end_by(r.signal_after_end);
  }
  return 0;
}

}  // namespace railcosim::cli
