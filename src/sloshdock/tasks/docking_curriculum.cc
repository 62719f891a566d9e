#include "sloshdock/tasks/docking_curriculum.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/portable_math.h"

namespace sloshdock::tasks {

double CurriculumScale(double start_scale, double fraction, double progress) {
  if (!(fraction > 0.0)) return 1.0;
  return start_scale + (1.0 - start_scale) * std::clamp(progress / fraction, 0.0, 1.0);
}

dynamics::DockingScenarioSpec CurriculumScenario(const dynamics::DockingScenarioSpec& scenario, double scale) {
  dynamics::DockingScenarioSpec scaled = scenario;
  scaled.start_speed_per_axis *= scale;
  scaled.start_attitude_error_deg *= scale;
  scaled.start_rate_deg *= scale;
  return scaled;
}

void ApplyCurriculumScale(const dynamics::DockingScenarioSpec& scenario, double scale,
                          dynamics::TankerState* state) {
  if (scale >= 1.0) return;
  const Eigen::Vector3d docked = dynamics::DockedPosition(scenario);
  Eigen::Vector3d offset = state->r_rsw - docked;
  offset.y() *= scale;
  offset.x() *= scale * scale;
  offset.z() *= scale * scale;
  Eigen::Vector3d r = docked + offset;
  if (r.norm() < scenario.keep_out_radius && !dynamics::InsideCorridor(scenario, r)) {
    const double depth = std::max(0.0, scenario.target_port.y() - r.y());
    const double allowed = 0.8 * depth * portable::Tan(scenario.corridor_half_angle_deg * M_PI / 180.0);
    const double lateral = std::hypot(offset.x(), offset.z());
    if (lateral > allowed) {
      const double cut = allowed / lateral;  // lateral > allowed >= 0
      r.x() = docked.x() + offset.x() * cut;
      r.z() = docked.z() + offset.z() * cut;
    }
  }
  state->r_rsw = r;
}

}  // namespace sloshdock::tasks
