#pragma once
// DIR/report.html (self-contained: inline SVG, no scripts from elsewhere) and DIR/summary.json of
// a campaign, from its database alone: `railcosim report DIR` rebuilds both. Sections: the
// campaign (name, description, base, swept keys, run counts and failures with their messages),
// metric vs a swept value with 95 % CI bands, outcome-class maps over two swept keys (shares per
// cell), outcome-class shares per point, packet drops by cause (shares) and by link.
#include <string>

#include "campaigns/campaign_results.h"
#include "campaigns/statistics.h"

namespace railcosim::campaigns {

std::string campaign_report_html(const CampaignData& data, const CampaignStats& stats);

// Reads DIR/campaign.sqlite and writes DIR/summary.json, DIR/runs.csv and DIR/report.html
// (each under a temporary name, renamed when complete).
void write_campaign_outputs(const std::string& dir);

}  // namespace railcosim::campaigns
