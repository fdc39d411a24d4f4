#pragma once
// One run assembled from a Scenario: the GSM-R/RBC network (net::GsmrNetwork, in its ideal
// configuration for network.model: ideal) with the scenario's attack and failure windows, the
// packet log, and the closed-loop trains::Fleet with its AMETS, observers and detector, on one
// core::SimContext. No I/O here: outputs/output_writer.h writes the results.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/sim_context.h"
#include "net/attack.h"
#include "net/gsmr_network.h"
#include "net/line_handover.h"
#include "net/line_layout.h"
#include "net/packet_log.h"
#include "scenarios/gain_cache.h"
#include "scenarios/run_options.h"
#include "scenarios/scenario.h"
#include "trains/fleet.h"
#include "synthesis/gain_synthesis.h"

namespace railcosim::scenarios {

// The pieces, exposed so that tests and `railcosim gains` see exactly what a run uses.
synthesis::GainProblem make_gain_problem(const Scenario& scenario);
// The bounds of the design search (lmi.accel_max, lmi.pole_max; the rest SynthesisOptions' defaults).
synthesis::SynthesisOptions make_synthesis_options(const Scenario& scenario);
// The fleet configuration; `gains` replaces scenario.gains (after synthesis).
trains::FleetConfig make_fleet_config(const Scenario& scenario);
// With platoons or network.line: every platoon's leader, and the cells and RBCs of the line at
// the start positions (scenarios/platoons.h, net/line_handover.h).
net::GsmrConfig make_network_config(const Scenario& scenario);
net::LineLayout make_line_layout(const Scenario& scenario);  // network.line
// An attack or failure target as network elements: "platoon:<name>" is every radio of the
// platoon, "section:<from>-<to>" every cell covering part of it, anything else parse_target().
std::vector<net::AttackTarget> expand_target(const Scenario& scenario, const std::string& name);
// "radio:3" -> AttackTarget::radio(3), "rbc:1" -> AttackTarget::rbc(1), ... Throws std::invalid_argument for an unknown name.
net::AttackTarget parse_target(const std::string& name);

// A denial window and where it came from.
struct Interval {
  net::AttackWindow window;
  std::string target;   // as written in the scenario
  bool failure = false; // timeline link_fail/link_recover (not an attack)
};
// One interval per element (a platoon or section target gives several, same `target` text).
std::vector<Interval> make_intervals(const Scenario& scenario);

// What a caller above (live/: the UDP co-simulation) attaches to one run's assembly.
struct SimulationHooks {
  // Returns the delivery model the fleet talks to, wrapping the scenario's `inner` one (which
  // keeps the packet log, attacks and timing). The result must not outlive the Simulation.
  std::function<std::unique_ptr<net::DeliveryModel>(core::SimContext& ctx, net::DeliveryModel& inner,
                                                    const net::Topology& topology)>
      wrap_network;
  // Called once the fleet is built (before anything runs): e.g. Fleet::set_control_source.
  std::function<void(trains::Fleet& fleet)> on_fleet;
};

class Simulation {
 public:
  // Builds everything (synthesising the gains first if the scenario asks for it; through `gains`
  // when given, so that runs posing the same gain problem share one synthesis). Throws
  // std::runtime_error / std::invalid_argument if the models reject the configuration.
  Simulation(const Scenario& scenario, std::uint64_t seed, GainCache* gains = nullptr,
             const SimulationHooks& hooks = {});
  // The same run from a scenario the caller gives up (std::move): the Simulation keeps it
  // instead of a copy (a caller that holds on to its own copy holds the scenario twice, 330 B
  // per train with platoons, plus resolved_yaml). Runs bit-identically to the const& form.
  Simulation(Scenario&& scenario, std::uint64_t seed, GainCache* gains = nullptr,
             const SimulationHooks& hooks = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Runs to the end (progress and fault injection from `options`). Throws core::EventError if an
  // event handler fails. With options.pace, the events run one at a time, each after
  // pace(its time) returned (live pacing to the wall clock).
  //
  // SLICES. The scheduler runs in slices of at most options.slice_s simulated seconds (and up to
  // every progress instant). After each slice, with every event up to slice_end() processed,
  // `after_slice` is called: that is where a caller drains the record tables (and the packet log)
  // to its sinks, so that no table grows with simulated time. Without it the tables keep every
  // row until the Simulation is destroyed. The time spent in after_slice is not counted in
  // wall_time_s(). With options.slice_rows (the default), a slice also ends at a sampling
  // instant (a multiple of simulation.sampling_period) by which it produced more than
  // slice_rows rows (rows_produced(): packet copies and table rows), counted as often as the
  // rest of the budget lasts at the highest rate per sampling period seen so far: the rows a
  // slice produces are then at most slice_rows plus about one sampling period's, however many
  // trains run (more if the rate jumps above every earlier period's). The packet log keeps, on
  // top, the copies opened after the oldest copy still in flight (it drains in the network's
  // order): on a network with delays, the rows of about one end-to-end delay.
  // The drains depend on the row counts alone (deterministic); a caller's files must not depend
  // on them.
  void run(const RunOptions& options, const std::function<void()>& after_slice = {});
  // The end of the last slice run: every event with time <= slice_end() has been processed.
  core::Time slice_end() const;
  // Rows produced so far, drained or not: packet copies opened and record table rows appended.
  std::uint64_t rows_produced() const;

  // The scenario run, without resolved_yaml (the file's text, which a caller that needs it has:
  // outputs/run.cpp writes scenario.yaml from its own copy; kept here it cost 160 B per train).
  const Scenario& scenario() const;
  std::uint64_t seed() const;
  const core::Recorder& recorder() const;
  core::Recorder& recorder();  // to drain its tables between slices
  const trains::FleetConfig& fleet_config() const;
  const trains::FleetSummary& summary() const;  // after run()
  const net::PacketLog& packet_log() const;
  net::PacketLog& packet_log();  // to drain its resolved copies between slices
  // The synthesis that produced the gains, if the scenario asked for it (gains: synthesize).
  const std::optional<synthesis::SynthesisResult>& synthesis() const;
  const std::vector<Interval>& intervals() const;
  // The network's rows for the intervals (classification, cut-off trains), same order.
  const std::vector<net::AttackRow>& attack_rows() const;
  double wall_time_s() const;
  // The fleets (one per platoon; 1 without `platoons`), the line's handover counts (null
  // without network.line) and the shared network.
  std::size_t platoons() const;
  const trains::Fleet& fleet(std::size_t platoon) const;
  const net::HandoverCounts* handovers() const;
  const net::GsmrNetwork& network() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace railcosim::scenarios
