// From a commanded body wrench to thruster on-times (pulse-width modulation inside one control
// step) and back to the wrench actually realised, docs/physics.md section 3.
//
// All thrusters switch on at the start of the control step and thruster i stays on for
// on_time(i) in [0, dt]. The average wrench over the step is influence * on_time / dt. The
// allocation is fuel-optimal (minimum total on-time). A command outside the layout's wrench
// set is scaled down along its own direction to the boundary and flagged as saturated.
#pragma once

#include <array>
#include <cstdint>

#include "sloshdock/dynamics/thrusters/thruster_layout.h"

namespace sloshdock::dynamics {

template <int kDim, int kThrusters>
struct PwmCommand {
  using Layout = ThrusterLayout<kDim, kThrusters>;
  typename Layout::OnTimes on_time = Layout::OnTimes::Zero();  // [s], each in [0, dt]
  typename Layout::Wrench commanded = Layout::Wrench::Zero();  // wrench asked for [N; N m]
  typename Layout::Wrench realised = Layout::Wrench::Zero();   // average wrench delivered [N; N m]
  // The part of the command the allocation could not aim at: commanded minus the wrench it
  // allocated for, before the minimum impulse bit [N; N m]; zero inside the wrench set.
  typename Layout::Wrench unachieved = Layout::Wrench::Zero();
  double impulse = 0.0;     // total impulse spent, sum of max_thrust * on_time [N s]
  bool saturated = false;   // the command was outside the wrench set and was scaled down
  bool quantised = false;   // an on-time was rounded to the minimum impulse bit (kRound)
};

// Allocates `commanded` [N; N m, body] over a control step of `dt` [s]. Never allocates memory.
// A non-finite command is a bug of the caller (asserted).
template <int kDim, int kThrusters>
void AllocatePwm(const ThrusterLayout<kDim, kThrusters>& layout,
                 const typename ThrusterLayout<kDim, kThrusters>::Wrench& commanded, double dt,
                 PwmCommand<kDim, kThrusters>* out);

// The tanker's allocation over its healthy thrusters: bit i of `excluded` set leaves thruster i
// out (an isolated fault). It aims at the achievable wrench closest to `commanded` in the
// normalised Euclidean norm
//   || (F_x, F_y, F_z) / F, (M_x, M_y, M_z) / (arm F) ||_2     (F = max_thrust)
// with the least total on-time among the on-times that give it; out->unachieved is the rest of
// the command and out->saturated says it is not zero. The layout's three groups (x force with
// M_z, y force with M_x, z force with M_y) are independent, and in each the healthy on-fractions
// span a box in the coordinates of the diamond's two generators, so the closest point is a
// clamp. With excluded == 0 this is AllocatePwm, bit for bit (which scales a command outside the
// set back along its ray instead). Never allocates memory.
void AllocateTankerPwm(const ThrusterLayout<6, 12>& layout, std::uint16_t excluded,
                       const typename ThrusterLayout<6, 12>::Wrench& commanded, double dt,
                       PwmCommand<6, 12>* out);

// Maps a normalised action in [-1, 1]^kDim (clipped) to a wrench: action .* wrench_limit.
template <int kDim, int kThrusters>
typename ThrusterLayout<kDim, kThrusters>::Wrench WrenchFromAction(
    const ThrusterLayout<kDim, kThrusters>& layout,
    const typename ThrusterLayout<kDim, kThrusters>::Wrench& action);

// The thrust history inside one control step as piecewise-constant windows, so that the
// integrator never steps across a switching instant. Window k spans [start(k), start(k+1))
// with the wrench `wrench[k]`; window_count windows cover [0, dt].
template <int kDim, int kThrusters>
struct ThrustWindows {
  static constexpr int kMaxWindows = 2 * kThrusters + 2;
  int window_count = 0;
  std::array<double, kMaxWindows + 1> start{};  // start[window_count] == dt [s]
  std::array<Eigen::Matrix<double, kDim, 1>, kMaxWindows> wrench{};  // [N; N m, body]
};

// Builds the windows of one control step of length dt. `delay` [s] (0 <= delay < dt) shifts
// the current command's pulses late by the actuation delay; the tail of `previous` (the
// previous step's on-times, also delayed) then fires during [0, delay). With delay 0 the
// previous command is ignored.
template <int kDim, int kThrusters>
void BuildThrustWindows(const ThrusterLayout<kDim, kThrusters>& layout,
                        const typename ThrusterLayout<kDim, kThrusters>::OnTimes& current,
                        const typename ThrusterLayout<kDim, kThrusters>::OnTimes& previous,
                        double dt, double delay, ThrustWindows<kDim, kThrusters>* out);

}  // namespace sloshdock::dynamics
