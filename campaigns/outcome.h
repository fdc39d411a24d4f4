#pragma once
// The outcome class of an attacked run against its golden run (the same scenario and seed with
// the attacks removed), ComFASE's classification made explicit for trains. In this order:
//   severe         the attacked run breaches safety where the golden run does not: a follower's
//                  spacing below the safety distance, divergence, or a missed detection (a denial
//                  the identification detector never flagged)
//   non_effective  no difference: every follower's position and velocity equal, bit for bit, at
//                  every recorded instant
//   negligible     max |S - S_golden| <= negligible_position and max |v - v_golden| <= negligible_velocity
//   benign         above either threshold, but no safety breach
// A breach the golden run has too is the scenario's, not the attack's, and does not make a run
// severe. docs/campaigns.md, "Outcome classes".
#include <string>

#include "campaigns/campaign.h"
#include "campaigns/campaign_results.h"
#include "outputs/run_record.h"
#include "scenarios/scenario.h"

namespace railcosim::campaigns {

// What the rule needs of the golden run.
struct GoldenFacts {
  bool diverged = false;
  double min_spacing_m = 0.0;  // NaN: undefined
};

struct Deviation {
  double position_m = 0.0, velocity_mps = 0.0;
  bool identical = false;
};

struct Classification {
  OutcomeClass outcome = OutcomeClass::benign;
  std::string severe_reason;  // "spacing", "diverged", "missed_detection", comma-separated
};

// thresholds.safety_distance_m, or the default: the service braking distance v^2 / (2 b) of the
// scenario's fastest initial speed v (leader or follower) and its weakest maximum braking
// deceleration b (vehicle.max_braking_decel): for section 4, 70^2 / (2 * 0.7) = 3500 m of the
// nominal 8000 m spacing.
double safety_distance_m(const OutcomeThresholds& thresholds, const scenarios::Scenario& scenario);

Classification classify(const outputs::RunRecord& attacked, const GoldenFacts& golden, const Deviation& deviation,
                        const OutcomeThresholds& thresholds, double safety_distance_m);

}  // namespace railcosim::campaigns
