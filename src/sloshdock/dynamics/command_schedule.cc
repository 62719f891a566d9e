#include "sloshdock/dynamics/command_schedule.h"

#include "sloshdock/common/error.h"

namespace sloshdock::dynamics {

CommandSchedule CommandSchedule::Read(const ConfigNode& root, const std::string& key, int dim) {
  CommandSchedule schedule;
  schedule.dim_ = dim;
  for (const ConfigNode& item : root.Sequence(key)) {
    CommandSegment segment;
    segment.start = -1.0;
    segment.end = -1.0;
    item.Read("start", &segment.start);
    item.Read("end", &segment.end);
    RequireNonNegative(item.PathOf("start"), segment.start);
    if (!(segment.end > segment.start)) {
      ThrowOutOfRange(item.PathOf("end"), segment.end,
                      "> start (" + FormatNumber(segment.start) + ")");
    }
    // Exactly one of action / wrench.
    const bool has_action = item.Has("action");
    const bool has_wrench = item.Has("wrench");
    if (has_action == has_wrench) {
      throw InputError("field '" + item.path() + "' must give exactly one of action or wrench");
    }
    segment.is_action = has_action;
    segment.value = Eigen::VectorXd::Zero(dim);
    item.ReadVector(has_action ? "action" : "wrench", dim, &segment.value);
    if (has_action) {
      for (int i = 0; i < dim; ++i) {
        RequireInRange(item.PathOf("action") + "[" + std::to_string(i) + "]", segment.value(i),
                       -1.0, 1.0);
      }
    }
    schedule.segments_.push_back(segment);
  }
  return schedule;
}

Eigen::VectorXd CommandSchedule::WrenchAt(double t, const Eigen::VectorXd& wrench_limit) const {
  Eigen::VectorXd wrench = Eigen::VectorXd::Zero(dim_);
  for (const CommandSegment& segment : segments_) {
    if (t < segment.start || t >= segment.end) continue;
    wrench += segment.is_action ? Eigen::VectorXd(segment.value.cwiseProduct(wrench_limit))
                                : segment.value;
  }
  return wrench;
}

}  // namespace sloshdock::dynamics
