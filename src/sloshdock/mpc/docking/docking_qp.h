// The docking QP of paper eq. 5 on the translation model (docs/physics.md sections 5 and 7):
//
//   min  sum_k ||s_k - s_f||^2_Omega + ||u_k||^2_R + terminal ||s_N - s_f||^2_{10 Omega}
//   s.t. s_{k+1} = A s_k + B u_k (exact ZOH of CW), |u_i| <= max_force (hard),
//        and soft (exact-penalty) state rows at every stage k >= 1:
//          rows 0-2   admissible zone box on the position (shrunk by constraint_margin),
//          rows 3-5   per-axis speed bound max_speed,
//          rows 6-9   approach corridor, a square pyramid inscribed in the 20 deg cone,
//          row  10    keep-out: tangent half-space n . r >= R_ko + constraint_margin,
//          rows 11-16 speed limit inside the keep-out zone,
//              |v_i| <= (1 - speed_margin) (v0 + c n_p . (r - p_port)) / sqrt(3)   (a box inside the ball, and
//              n_p . (r - p_port) <= |r - p_port|, so both are inner approximations).
//
// The non-convex parts are convexified about the previous plan's stage positions p_k: a stage
// whose p_k lies in the corridor pyramid within keep_out_radius + activation_margin of the
// target gets the corridor rows, any other stage the tangent half-space with n = p_k / |p_k|
// (the "rotating tangent half-space"); the speed-limit rows act
// at stages whose p_k is within keep_out_radius + activation_margin of the target. Unused rows
// have infinite bounds, so every QP of a run has the same structure. The state is the dry CoM's
// [r, v] in RSW; u is the thrust force in RSW [N].
//
// input_cost l1 replaces ||u||^2_R by the planned impulse l1_force_weight * stage_dt * |u_k|_1
// (plus l1_force_quadratic_weight ||u||^2 for conditioning): three more soft rows 17-19 at
// every stage, u_i in [0, 0] with the exact-penalty weight as the price, so the slacks are the
// positive and negative parts of u_i (unbounded at stage N; stage 0 then carries unbounded
// state rows 0-16 too, so every stage has the same rows and warm starts shift whole).
#pragma once

#include <vector>

#include "sloshdock/dynamics/docking/docking_scenario.h"
#include "sloshdock/mpc/docking/cw_discretization.h"
#include "sloshdock/mpc/docking/mpc_spec.h"
#include "sloshdock/mpc/qp/ocp_qp.h"

namespace sloshdock::mpc {

using DockingQp = OcpQp<6, 3>;
using DockingQpSolution = OcpQpSolution<6, 3>;

class DockingQpBuilder {
 public:
  static constexpr int kRowsPerStage = 17;    // state rows of stages 1..N
  static constexpr int kL1RowsPerStage = 3;   // input rows of stages 0..N-1 (input_cost l1)

  // mass [kg] of the whole vehicle (liquid rigid), mean_motion [rad/s]. The target state s_f is
  // the contact target (ContactTarget).
  DockingQpBuilder(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario, double mass,
                   double mean_motion);
  // The same with another target state s_f (dry CoM [r, v], RSW), e.g. the transfer's gate.
  DockingQpBuilder(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario, double mass,
                   double mean_motion, const Vector6& target);

  // The planner flies to contact (docs/physics.md 5): the docked position moved contact_overshoot
  // beyond the port plane along +S, with velocity contact_speed along +S.
  static Vector6 ContactTarget(const MpcSpec& spec, const dynamics::DockingScenarioSpec& scenario);

  // Shrinking mode: the time [s] from which stages carry the terminal weight (spec.docking_time
  // until set).
  void SetArrivalTime(double t) { arrival_time_ = t; }
  double arrival_time() const { return arrival_time_; }

  // Builds the QP for the current state s0 at time t [s]. `linearisation_positions` holds
  // the N + 1 stage positions about which the non-convex rows are convexified (the previous
  // plan, shifted). Reuses `qp`'s storage when it already has this structure.
  void Build(const Vector6& s0, const std::vector<Eigen::Vector3d>& linearisation_positions,
             double t, DockingQp* qp) const;

  // The largest slack of the state rows of `solution` [m or m/s]: how far the plan breaks a
  // soft constraint (the l1 input rows' slacks are the planned force, not a violation).
  double StateRowSlack(const DockingQpSolution& solution) const;

  const CwDiscrete& model() const { return model_; }
  const CwContinuous& continuous_model() const { return continuous_; }
  const Vector6& target_state() const { return target_; }
  const MpcSpec& spec() const { return spec_; }
  const dynamics::DockingScenarioSpec& scenario() const { return scenario_; }

 private:
  MpcSpec spec_;
  dynamics::DockingScenarioSpec scenario_;
  CwDiscrete model_;
  CwContinuous continuous_;
  Vector6 target_ = Vector6::Zero();
  double arrival_time_ = 0.0;
};

}  // namespace sloshdock::mpc
