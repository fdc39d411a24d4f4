#pragma once
// The plots of a run's report, built once from its record and thinned series and used twice:
// inline in report.html and as standalone figure files (`railcosim report DIR --figures OUT`).
//
// One colour per node in every plot: the leader black, follower i the (i−1)-th of the seven
// other Okabe–Ito colours. With more followers than colours, a subset is drawn in colour (the
// first, the last, the one with the largest peak position error and evenly spaced ones between)
// and all followers as one grey min–max envelope; the subset is the same in every plot, so a
// colour still names one train, and every plot says which trains it draws.
#include <string>
#include <vector>

#include "outputs/report_series.h"
#include "outputs/run_record.h"

namespace railcosim::outputs {

struct ReportPlot {
  std::string id;       // the element id in report.html (position_error, ...)
  std::string file;     // the figure file's stem: the paper's figure where one corresponds
                        // (fig05-position-error), else the plot's name (accel-demand)
  std::string section;  // the report section it belongs to (Tracking, Triggering and detection, Packet drops)
  std::string svg;      // a bare <svg> (svg::figure / svg::standalone wrap it)
};

// The followers drawn in colour, in id order, and their colours; the leader is "#000000".
struct NodeColors {
  std::vector<std::uint32_t> drawn;
  std::vector<std::string> colors;  // colors[k] is drawn[k]'s
  bool subset = false;              // fewer drawn than followers (an envelope shows the rest)
  std::string color_of(std::uint32_t id) const;  // grey for a follower not drawn
};

NodeColors node_colors(const RunRecord& record);

// Time plots from the series (if they have timeseries / events), then the drop bar charts.
// `packets_recorded` is false for a folder whose drops cannot be known (written before the
// packet accounting, without packets.csv): the drop charts then say so instead of "none".
std::vector<ReportPlot> report_plots(const RunRecord& record, const ReportSeries& series, bool packets_recorded = true);

}  // namespace railcosim::outputs
