// The latch valves of the tanker's 12 thrusters (docs/physics.md 5b): hardware of the truth,
// commanded by fault isolation. A valve closes kCloseDelay after its command; from then on its
// thruster fires nothing, whatever the allocation or a stuck-on fault asks (so an isolated
// stuck-on thruster becomes a failed-off one). All valves start open.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

namespace sloshdock::dynamics {

class ThrusterValves {
 public:
  static constexpr double kCloseDelay = 0.5;  // from the close command to a shut valve [s] [assumption]

  ThrusterValves() { closed_from_.fill(std::numeric_limits<double>::infinity()); }

  // Commands thruster `thruster`'s (0-11) valve shut at `time` [s]; it is shut from
  // time + kCloseDelay. A second command keeps the earlier closing.
  void Close(int thruster, double time);
  bool any_closed() const { return any_closed_; }
  // From when thruster i fires nothing [s] (+inf: open).
  double closed_from(int thruster) const { return closed_from_[thruster]; }
  // Cuts the on-times [s] of the control step [time, time + dt) of every thruster whose valve
  // shuts inside or before it (all thrusters switch on at the step's start).
  void Apply(double time, double dt, Eigen::Matrix<double, 12, 1>* on_time) const;

  // For a mid-episode save; LoadState throws InputError on text SaveState did not write.
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  std::array<double, 12> closed_from_;
  bool any_closed_ = false;  // some closing time is finite (kept so that open valves cost nothing)
};

}  // namespace sloshdock::dynamics
