#pragma once
// `railcosim live`: one scenario run as a live co-simulation (docs/live.md). Every node (leader,
// followers, RBCs) is a UDP endpoint on 127.0.0.1 (endpoints.h); simulated time is paced to the
// wall clock x speed (pacer.h); the scenario's delivery model still decides every delivery and
// drop, and the trains use the datagrams' bytes (live_network.h). Floods from the scenario's
// `live` section hit their endpoints (flood.h); one follower's controller may be an external
// process (`external`). The run folder is a normal run folder (outputs/run.h) plus
//   endpoints.json  every endpoint's name, id and port, the session, the key files: written as
//                   soon as the sockets are bound (before the simulation starts), so that a
//                   client can find them (LiveOptions::on_endpoints says where);
//   live.json       the statistics: per endpoint, pacing, floods, the external controller;
//   live.keys       the generated key file (mode 0600), unless a key file was given (one inside
//                   the folder --force replaces is copied here: it would go with the old folder);
//   external-N.key  with --external N: the key of that link only, for the controller's process.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "live/interrupted.h"
#include "outputs/run.h"
#include "scenarios/run_options.h"
#include "scenarios/scenario.h"

namespace railcosim::live {

struct LiveOptions {
  double speed = 1.0;                    // simulated seconds per wall second
  std::string keys_path;                 // empty: generate DIR/live.keys
  std::optional<std::uint32_t> external; // follower whose controller is an external process
  // Told the path of endpoints.json once the sockets are bound: DIR/endpoints.json, or, when DIR
  // exists and is being replaced (--force), the temporary folder's until the commit.
  std::function<void(const std::string& path)> on_endpoints;
  std::vector<std::string> notes;        // for live.json `notes` (LiveScenario::notes)
  // Caught while the run goes (SIGINT, SIGTERM for the command; empty: none). One that comes
  // before the simulation's end stops the run: it is undone and run_live throws Interrupted.
  std::vector<int> stop_signals;
};

struct LiveResult {
  outputs::RunRecord record;
  nlohmann::json live;  // what live.json holds
  // A stop signal that came after the simulation's end, while the outputs were written: the run
  // is complete and committed; the caller should still stop (0: none came).
  int signal_after_end = 0;
};

// Throws what run_scenario throws, Interrupted (interrupted.h) for a stop signal, KeyFileError for
// a bad key file, std::invalid_argument for bad options (a speed speed_problem refuses, pacer.h;
// the external train; an external controller without controller.hold: sampled) and for a
// scenario with platoons or network.line (load_live_scenario refuses those first, at their key),
// std::runtime_error if a socket cannot be bound or the external controller did not register
// within live.external_wait.
LiveResult run_live(scenarios::Scenario scenario, scenarios::RunOptions options, const LiveOptions& live);

}  // namespace railcosim::live
