#include "campaigns/trace.h"

#include <cmath>

#include "core/record_table.h"

namespace railcosim::campaigns {

void TraceRecorder::row(const core::RecordTable& table, std::size_t index) {
  if (!columns_known_) {
    train_ = table.column_index("train");
    position_ = table.column_index("position");
    velocity_ = table.column_index("velocity");
    columns_known_ = true;
  }
  if (table.at(index, train_).integer == 0) return;  // the leader is the same in both runs
  out_.position_m.push_back(table.at(index, position_).real);
  out_.velocity_mps.push_back(table.at(index, velocity_).real);
}

void TraceComparator::row(const core::RecordTable& table, std::size_t index) {
  if (!columns_known_) {
    train_ = table.column_index("train");
    pos_col_ = table.column_index("position");
    vel_col_ = table.column_index("velocity");
    columns_known_ = true;
  }
  if (table.at(index, train_).integer == 0) return;
  if (compared_ >= golden_.rows()) {  // the golden run stopped earlier (it diverged)
    identical_ = false;
    return;
  }
  const double p = table.at(index, pos_col_).real, v = table.at(index, vel_col_).real;
  const double gp = golden_.position_m[compared_], gv = golden_.velocity_mps[compared_];
  ++compared_;
  if (p != gp || v != gv) identical_ = false;
  // fmax ignores a NaN operand; a non-finite state is the run's divergence, reported as such.
  position_ = std::fmax(position_, std::fabs(p - gp));
  velocity_ = std::fmax(velocity_, std::fabs(v - gv));
}

}  // namespace railcosim::campaigns
