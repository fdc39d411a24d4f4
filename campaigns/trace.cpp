#include "campaigns/trace.h"

#include <cmath>

#include "core/record_table.h"

namespace railcosim::campaigns {

SeriesColumns SeriesColumns::of(const core::RecordTable& table) {
  return {table.column_index("train"), table.column_index("position"), table.column_index("velocity")};
}

void TraceRecorder::row(const core::RecordTable& table, std::size_t index) {
  if (!columns_) columns_ = SeriesColumns::of(table);
  if (table.at(index, columns_->train).integer == 0) return;  // the leader is the same in both runs
  out_.position_m.push_back(table.at(index, columns_->position).real);
  out_.velocity_mps.push_back(table.at(index, columns_->velocity).real);
}

void TraceComparator::row(const core::RecordTable& table, std::size_t index) {
  if (!columns_) columns_ = SeriesColumns::of(table);
  if (table.at(index, columns_->train).integer == 0) return;
  if (compared_ >= golden_.rows()) {  // the golden run stopped earlier (it diverged)
    identical_ = false;
    return;
  }
  const double p = table.at(index, columns_->position).real, v = table.at(index, columns_->velocity).real;
  const double gp = golden_.position_m[compared_], gv = golden_.velocity_mps[compared_];
  ++compared_;
  if (p != gp || v != gv) identical_ = false;
  // fmax ignores a NaN operand; a non-finite state is the run's divergence, reported as such.
  position_ = std::fmax(position_, std::fabs(p - gp));
  velocity_ = std::fmax(velocity_, std::fabs(v - gv));
}

}  // namespace railcosim::campaigns
