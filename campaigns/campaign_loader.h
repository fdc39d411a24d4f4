#pragma once
// Strict reading of a campaign file (campaigns/campaign.h). Every problem is a
// scenarios::ValidationError "file:line:col: error: what; expected": unknown keys (did you mean),
// a missing or unreadable base, a key path that is not a --set path, empty lists, zip lists of
// different lengths, replicates together with seeds, a distribution that is not one of
// uniform/choice/normal or has bad parameters, a key both swept and sampled.
// The base scenario is loaded once to check it (its errors point into it). Each swept or
// sampled key path is checked against it: its first value (point 0, sample 0) is applied to the
// base tree after the earlier keys' first values, and the scenario is read; an error at the
// campaign key (unknown key, bad path, index past the end, an attack's end and duration both
// given) refuses the campaign. An error about a value is not the campaign's: the points are
// checked when they run, and a point that fails validation is a failed run. Keys are applied in
// the plan's order (grid, zip, monte_carlo.sample), so a key may set a key inside an earlier
// one's value; one that would replace an earlier key (its path is a prefix of it) is refused.
#include <string>

#include "campaigns/campaign.h"

namespace railcosim::campaigns {

Campaign load_campaign(const std::string& path);
// The same from text; `file` names it in messages and anchors the relative base path.
Campaign load_campaign_text(const std::string& text, const std::string& file);

}  // namespace railcosim::campaigns
