#pragma once
// Strict reading of a campaign file (campaigns/campaign.h). Every problem is a
// scenarios::ValidationError "file:line:col: error: what; expected": unknown keys (did you mean),
// a missing or unreadable base, a key path that is not a --set path, empty lists, zip lists of
// different lengths, replicates together with seeds, a distribution that is not one of
// uniform/choice/normal or has bad parameters, a key both swept and sampled.
// The base scenario is loaded once to check it; the points are checked when they run (a point
// that fails validation is a failed run, not a failed campaign).
#include <string>

#include "campaigns/campaign.h"

namespace railcosim::campaigns {

Campaign load_campaign(const std::string& path);
// The same from text; `file` names it in messages and anchors the relative base path.
Campaign load_campaign_text(const std::string& text, const std::string& file);

}  // namespace railcosim::campaigns
