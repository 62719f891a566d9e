#include "sloshdock/dynamics/thrusters/thruster_valves.h"

#include <algorithm>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/state_archive.h"

namespace sloshdock::dynamics {

namespace {
constexpr char kStateTag[] = "thruster-valves";
}  // namespace

void ThrusterValves::Close(int thruster, double time) {
  SLOSHDOCK_ASSERT(thruster >= 0 && thruster < 12, "a valve index outside 0-11");
  SLOSHDOCK_ASSERT(std::isfinite(time), "a valve command at a non-finite time");
  closed_from_[thruster] = std::min(closed_from_[thruster], time + kCloseDelay);
  any_closed_ = true;
}

void ThrusterValves::Apply(double time, double dt, Eigen::Matrix<double, 12, 1>* on_time) const {
  if (!any_closed_) return;
  for (int i = 0; i < 12; ++i) {
    (*on_time)(i) = std::clamp(std::min((*on_time)(i), closed_from_[i] - time), 0.0, dt);
  }
}

std::string ThrusterValves::SaveState() const {
  StateWriter out(kStateTag);
  for (double t : closed_from_) out.Value(t);
  return out.bytes();
}

void ThrusterValves::LoadState(const std::string& bytes) {
  StateReader in(bytes, kStateTag);
  std::array<double, 12> closed_from{};
  bool any = false;
  for (double& t : closed_from) {
    t = in.Value<double>("valve closing time");
    if (std::isnan(t) || t == -std::numeric_limits<double>::infinity()) in.Fail("a valve closing time out of range");
    any = any || std::isfinite(t);
  }
  in.Finish();
  closed_from_ = closed_from;
  any_closed_ = any;
}

}  // namespace sloshdock::dynamics
