// The fixed inner loop of the docking task's hierarchical action (task.action_mode: velocity)
// [beyond the paper]: the agent commands a velocity, this loop turns it into the body
// wrench, as in Hovell and Ulrich's "deep guidance" (the learned policy guides, a fixed
// controller tracks).
//
// Action a in [-1, 1]^3 -> commanded dry-CoM velocity relative to RSW, per axis
//   v_cmd = speed_limit sign(a) |a|^exponent            [m/s, RSW]
// (an exponent above 1 is finer near zero, where docking needs centimetres per second).
// Speed governor (the scenario's speed limit kept by construction): the command's magnitude is
// capped at
//   v_max(r) = margin (speed_limit_base + speed_limit_slope |r - p_port|)
//              + ramp max(0, |r| - keep_out_radius),
// the limit the judge applies inside the keep-out radius, with a margin for the loop's lag, and
// rising outside it so that the chaser slows before it crosses in. Without it a learner that
// crosses at the far-field speed breaks the limit and fails; it learns to hover outside 10 m.
// Approach gate (a shield, applied before the governor): within gate_margin of the keep-out
// sphere, and outside the gate cone about the approach axis, of radius
//   gate_floor + gate_cone tan(corridor half-angle) g,   g = distance still to go along +S to
//   the docked position [m],
// the command's component toward the target centre is removed, and inside the sphere so is its
// component widening the lateral offset from the axis; what is left slides the chaser round the
// sphere toward the axis. The cone lies inside the corridor (whose radius at the same place is
// tan(half-angle) (g + 1 m)), and at the port it is gate_floor wide, inside the capture
// envelope's 0.10 m. Without it an exploring command near the target leaves the narrow corridor
// or touches the port off-centre (a collision), the failure penalty follows, and the learner's
// best is to back out of the sphere and wait.
// Zone keeper (after the gate): per RSW axis, the command's speed toward a wall of the admissible
// zone is at most zone_ramp x (distance to that wall - zone_margin), so the chaser slows to a
// stop zone_margin inside the zone. Without it SAC's exploration (uniform actions at first, then
// the entropy bonus) leaves the zone's 20 m W extent in nearly every early episode.
// All three are fixed rules of the inner loop, not planning; the agent still chooses where to go;
// the measurements behind each: docs/tasks.md, "Docking tasks".
// Translation: a proportional velocity loop with the Clohessy-Wiltshire free-fall acceleration
// fed forward, on the vehicle's whole mass (liquid rigid):
//   F_rsw = m (gain (v_cmd - v) - a_cw(r, v)),
// rotated to body axes and scaled down as a whole when an axis exceeds its force limit (the
// direction is kept). Rotation: the MPC-only controller's attitude LQR (mpc/attitude/attitude_tracker.h,
// a fixed-gain state feedback, not the planner) holds the docking attitude given that force.
// No MPC is involved: the standalone methods stay RL alone.
#pragma once

#include <Eigen/Core>

#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/dynamics/tanker/tanker_dynamics.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"
#include "sloshdock/mpc/attitude/attitude_tracker.h"

namespace sloshdock::tasks {

struct VelocityCommandSpec {
  double speed_limit = 0.2;  // |v_cmd| per axis at |a| = 1 [m/s]
  double exponent = 2.0;     // of |a| [-], >= 1
  double gain = 0.2;         // velocity loop gain [1/s]
  double governor_margin = 0.7;  // share of the scenario's speed limit allowed (0 = no governor)
  double governor_ramp = 0.02;   // rise of the cap per metre outside the keep-out radius [1/s]
  double gate_cone = 0.6;        // gate cone's share of the corridor's tan(half-angle) (0 = no gate)
  double gate_floor = 0.05;      // the gate cone's radius at the docked position [m]
  double gate_margin = 3.0;      // the gate acts within keep_out_radius + this [m]
  double zone_ramp = 0.02;       // zone keeper: outward speed per metre from a wall [1/s] (0 = off)
  double zone_margin = 1.0;      // zone keeper: it stops the chaser this far inside a wall [m]
};

// Throws InputError naming "task.velocity_<field>" and its range.
void ValidateVelocityCommandSpec(const VelocityCommandSpec& spec);

// v_cmd of a normalised action (clipped to [-1, 1]) [m/s, RSW].
Eigen::Vector3d CommandedVelocity(const VelocityCommandSpec& spec, const Eigen::Vector3d& action);

// v_cmd through the approach gate at the dry-CoM position r [m, RSW] (unchanged when gate_cone
// is 0, farther than keep_out_radius + gate_margin, or inside the gate cone).
Eigen::Vector3d GatedVelocity(const VelocityCommandSpec& spec, const dynamics::DockingScenarioSpec& scenario,
                              const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd);

// v_cmd through the zone keeper at the dry-CoM position r [m, RSW] (unchanged when zone_ramp is 0).
Eigen::Vector3d ZoneKeptVelocity(const VelocityCommandSpec& spec, const dynamics::DockingScenarioSpec& scenario,
                                 const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd);

// The gate, the zone keeper, then the governor: what the inner loop tracks.
Eigen::Vector3d ShieldedVelocity(const VelocityCommandSpec& spec, const dynamics::DockingScenarioSpec& scenario,
                                 const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd);

// v_cmd with its magnitude capped by the speed governor at the dry-CoM position r [m, RSW]
// (unchanged when governor_margin is 0).
Eigen::Vector3d GovernedVelocity(const VelocityCommandSpec& spec, const dynamics::DockingScenarioSpec& scenario,
                                 const Eigen::Vector3d& r_rsw, const Eigen::Vector3d& v_cmd);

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
