#pragma once
// The time plots of the report, kept at bounded size while a run streams its tables (or while
// `railcosim report DIR` reads the CSV files back): per train, an evenly thinned copy of its
// timeseries rows and of its inter-event intervals. Thinning keeps every stride-th point and
// doubles the stride whenever 2·cap points are held, so a series holds between cap and 2·cap
// points however long the run; both ways of feeding give the same points, hence the same report.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/record_table.h"

namespace railcosim::outputs {

class CsvReader;

// Plotted timeseries columns, in this order.
enum class Plotted : std::size_t {
  position_error, velocity_error, position, velocity, accel_demand, beta, threshold, count
};

// Point i stands for the rows offered from its own to the next kept one (a bucket of `stride`
// rows): y is the bucket's first value, low and high its smallest and largest (NaN ignored), so
// a fast oscillation thinned away still shows as an envelope.
struct ThinnedSeries {
  std::vector<double> t;
  std::array<std::vector<double>, static_cast<std::size_t>(Plotted::count)> y, low, high;
  std::uint64_t offered = 0;  // points offered so far
  std::uint64_t stride = 1;
};

struct ThinnedPoints {
  std::vector<double> x, y;
  std::uint64_t offered = 0;
  std::uint64_t stride = 1;
};

class ReportSeries {
 public:
  // `trains` (leader included) sizes the per-train budget, so that the report of a long fleet
  // stays small too.
  explicit ReportSeries(std::size_t trains);
  // The sinks point back at their ReportSeries: a copy or move re-seats them.
  ReportSeries(const ReportSeries& other);
  ReportSeries(ReportSeries&& other) noexcept;
  ReportSeries& operator=(const ReportSeries& other);
  ReportSeries& operator=(ReportSeries&& other) noexcept;

  // From the fleet's record tables ("<prefix>series", "<prefix>events") as they are drained.
  core::RowSink& series_sink() { return series_sink_; }
  core::RowSink& events_sink() { return events_sink_; }
  // From the files of a run folder (read to the end; CsvError on a damaged record).
  void read_timeseries(CsvReader& csv);
  void read_events(CsvReader& csv);

  const std::map<std::int64_t, ThinnedSeries>& series() const { return series_; }
  const std::map<std::int64_t, ThinnedPoints>& inter_event() const { return inter_event_; }
  std::size_t series_cap() const { return series_cap_; }

  // Whether the time plots / the inter-event plot have a source: timeseries.csv / events.csv in
  // the run folder (a run sets them from outputs.files, so that its report is its folder's).
  bool has_timeseries = true;
  bool has_events = true;

 private:
  struct SeriesSink : core::RowSink {
    ReportSeries* self = nullptr;
    std::array<std::size_t, static_cast<std::size_t>(Plotted::count)> columns{};
    std::size_t t = 0, train = 0;
    bool known = false;
    void row(const core::RecordTable& table, std::size_t index) override;
  };
  struct EventsSink : core::RowSink {
    ReportSeries* self = nullptr;
    std::map<std::int64_t, core::Time> last_send;
    std::size_t t = 0, train = 0, kind = 0;
    bool known = false;
    void row(const core::RecordTable& table, std::size_t index) override;
  };
  // Whether the next point of this series is kept (counts it either way).
  static bool take(std::uint64_t& offered, std::uint64_t stride) { return offered++ % stride == 0; }
  // One row of a train: a new point (at time_of(), called only then: formatting a time is not
  // free) or into the last point's bucket.
  template <class TimeOf>
  void offer(ThinnedSeries& s, TimeOf time_of, const std::array<double, static_cast<std::size_t>(Plotted::count)>& v);
  void kept(ThinnedSeries& s);
  void kept(ThinnedPoints& p);

  std::size_t series_cap_, points_cap_;
  std::map<std::int64_t, ThinnedSeries> series_;
  std::map<std::int64_t, ThinnedPoints> inter_event_;
  SeriesSink series_sink_;
  EventsSink events_sink_;
};

}  // namespace railcosim::outputs
