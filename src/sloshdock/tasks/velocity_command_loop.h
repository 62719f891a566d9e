// The fixed inner loop of the docking task's hierarchical action (task.action_mode: velocity;
// issue 20) [beyond the paper]: the agent commands a velocity, this loop turns it into the body
// wrench, as in Hovell and Ulrich's "deep guidance" (the learned policy guides, a fixed
// controller tracks).
//
// Action a in [-1, 1]^3 -> commanded dry-CoM velocity relative to RSW, per axis
//   v_cmd = speed_limit sign(a) |a|^exponent            [m/s, RSW]
// (an exponent above 1 is finer near zero, where docking needs centimetres per second).
// Translation: a proportional velocity loop with the Clohessy-Wiltshire free-fall acceleration
// fed forward, on the vehicle's whole mass (liquid rigid):
//   F_rsw = m (gain (v_cmd - v) - a_cw(r, v)),
// rotated to body axes and scaled down as a whole when an axis exceeds its force limit (the
// direction is kept). Rotation: the MPC-only controller's attitude LQR (mpc/attitude_tracker.h,
// a fixed-gain state feedback, not the planner) holds the docking attitude given that force.
// No MPC is involved: the standalone methods stay RL alone.
#pragma once

#include <Eigen/Core>

#include "sloshdock/dynamics/tanker/tanker_dynamics.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"
#include "sloshdock/mpc/attitude_tracker.h"

namespace sloshdock::tasks {

struct VelocityCommandSpec {
  double speed_limit = 0.2;  // |v_cmd| per axis at |a| = 1 [m/s]
  double exponent = 2.0;     // of |a| [-], >= 1
  double gain = 0.2;         // velocity loop gain [1/s]
};

// Throws InputError naming "task.velocity_<field>" and its range.
void ValidateVelocityCommandSpec(const VelocityCommandSpec& spec);

// v_cmd of a normalised action (clipped to [-1, 1]) [m/s, RSW].
Eigen::Vector3d CommandedVelocity(const VelocityCommandSpec& spec, const Eigen::Vector3d& action);

class VelocityCommandLoop {
 public:
  // The model supplies mass, mean motion and limits; `attitude` the LQR's tuning.
  VelocityCommandLoop(const VelocityCommandSpec& spec, const mpc::AttitudeTrackerSpec& attitude,
                      const dynamics::TankerModel& model);

  // Body wrench [N, N m] that tracks v_cmd [m/s, RSW] and holds the docking attitude.
  dynamics::TankerWrench Wrench(const dynamics::TankerState& state, const Eigen::Vector3d& v_cmd) const;

 private:
  VelocityCommandSpec spec_;
  mpc::AttitudeTracker attitude_;
  dynamics::OrbitModel nominal_orbit_;  // Clohessy-Wiltshire at the model's mean motion
  double mass_ = 0.0;
  Eigen::Vector3d force_limit_ = Eigen::Vector3d::Zero();
};

}  // namespace sloshdock::tasks
