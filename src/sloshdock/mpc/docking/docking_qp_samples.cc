#include "sloshdock/mpc/docking/docking_qp_samples.h"

#include <cmath>

#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/mpc/attitude/attitude_tracker.h"
#include "sloshdock/mpc/docking/mpc_planner.h"

namespace sloshdock::mpc {

namespace {

Eigen::Vector3d RandomUnit(Rng* rng) {
  Eigen::Vector3d v(rng->Normal(), rng->Normal(), rng->Normal());
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitX();
}

// One initial state per region, cycling through the regions.
Vector6 SampleState(int index, const dynamics::DockingScenarioSpec& sc, Rng* rng, const char** region) {
  Vector6 s = Vector6::Zero();
  Eigen::Vector3d r, v;
  switch (index % 6) {
    case 0:  // anywhere in the start box, slow
      *region = "start_box";
      for (int i = 0; i < 3; ++i) r(i) = rng->Uniform(sc.start_min(i), sc.start_max(i));
      v = 0.05 * Eigen::Vector3d(rng->Uniform(-1, 1), rng->Uniform(-1, 1), rng->Uniform(-1, 1));
      break;
    case 1: {  // against a zone wall, moving out
      *region = "zone_wall";
      const int axis = rng->Uniform() < 0.5 ? 0 : 2;
      const double side = rng->Uniform() < 0.5 ? -1.0 : 1.0;
      for (int i = 0; i < 3; ++i) r(i) = rng->Uniform(sc.start_min(i), sc.start_max(i));
      r(axis) = side * (sc.zone_max(axis) - rng->Uniform(0.6, 1.5));
      v = 0.05 * Eigen::Vector3d(rng->Uniform(-1, 1), rng->Uniform(-1, 1), rng->Uniform(-1, 1));
      v(axis) = side * rng->Uniform(0.05, 0.1);
      break;
    }
    case 2: {  // just outside the keep-out sphere, away from the corridor, heading in
      *region = "keep_out";
      Eigen::Vector3d direction = RandomUnit(rng);
      if (direction.y() < 0.0 && std::hypot(direction.x(), direction.z()) < 0.5) direction.x() += 1.0;
      direction.z() *= 0.3;
      r = rng->Uniform(10.8, 13.0) * direction.normalized();
      v = -rng->Uniform(0.03, 0.08) * r.normalized();
      break;
    }
    case 3: {  // in the corridor near its wall, drifting out of it
      *region = "corridor";
      const double depth = rng->Uniform(3.0, 12.0);
      const double half_width =
          depth * portable::Tan(sc.corridor_half_angle_deg * M_PI / 180.0) / std::sqrt(2.0);
      const double side_x = rng->Uniform() < 0.5 ? -1.0 : 1.0;
      const double side_z = rng->Uniform() < 0.5 ? -1.0 : 1.0;
      r = sc.target_port + Eigen::Vector3d(side_x * rng->Uniform(0.7, 0.95) * half_width, -depth,
                                           side_z * rng->Uniform(0.0, 0.95) * half_width);
      v = Eigen::Vector3d(side_x * rng->Uniform(0.02, 0.06), rng->Uniform(0.0, 0.05),
                          side_z * rng->Uniform(0.0, 0.03));
      break;
    }
    case 4:  // close to the docked position
      *region = "port";
      r = dynamics::DockedPosition(sc) + Eigen::Vector3d(rng->Uniform(-0.2, 0.2), -rng->Uniform(0.5, 4.0),
                                                          rng->Uniform(-0.2, 0.2));
      v = Eigen::Vector3d(rng->Uniform(-0.02, 0.02), rng->Uniform(0.0, 0.06), rng->Uniform(-0.02, 0.02));
      break;
    default:  // fast, above the speed bound
      *region = "fast";
      for (int i = 0; i < 3; ++i) r(i) = rng->Uniform(sc.start_min(i), sc.start_max(i));
      v = rng->Uniform(0.12, 0.2) * RandomUnit(rng);
      break;
  }
  s << r, v;
  return s;
}

}  // namespace

std::vector<DockingQpSample> MakeDockingQpSamples(int count, int horizon, double stage_dt,
                                                  std::uint64_t seed, const MpcSpec& base) {
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcSpec spec = base;
  spec.horizon = horizon;
  spec.stage_dt = stage_dt;
  spec.replan_period = stage_dt;
  const dynamics::DockingScenarioSpec scenario;
  Rng rng(seed);
  std::vector<DockingQpSample> samples;
  for (int i = 0; i < count; ++i) {
    DockingQpSample sample;
    const Vector6 s0 = SampleState(i, scenario, &rng, &sample.region);
    // The planner's own convexification rounds pick the linearisation; its last QP is the sample.
    MpcPlanner planner(spec, scenario, model.total_mass, model.orbit.mean_motion);
    planner.Plan(0.0, s0);
    sample.qp = planner.last_qp();
    samples.push_back(std::move(sample));
  }
  return samples;
}

std::vector<DockingQp> MakeClosedLoopDockingQps(int count, int horizon, std::uint64_t seed,
                                                const MpcSpec& base) {
  const dynamics::TankerModel model = dynamics::BuildTankerModel(dynamics::TankerSpec());
  MpcSpec spec = base;
  spec.horizon = horizon;
  const dynamics::DockingScenarioSpec scenario;
  Rng rng(seed);
  dynamics::TankerState state =
      dynamics::SampleDockingInitialState(scenario, model.orbit.mean_motion, &rng);
  MpcPlanner planner(spec, scenario, model.total_mass, model.orbit.mean_motion);
  const AttitudeTracker attitude(AttitudeTrackerSpec(), model);
  std::vector<DockingQp> qps;
  dynamics::TankerStepOutput out;
  while (static_cast<int>(qps.size()) < count && state.time < scenario.time_limit) {
    Vector6 s;
    s << state.r_rsw, state.v_rsw;
    if (planner.ReplanDue(state.time, s)) {
      planner.Plan(state.time, s);
      qps.push_back(planner.last_qp());
    }
    const Eigen::Vector3d force_body = state.q_rsw_body.conjugate() * planner.Force(state.time);
    dynamics::TankerWrench wrench;
    wrench << force_body, attitude.Torque(state, dynamics::DockingAttitude(), force_body);
    dynamics::StepTanker(model, wrench, &state, &out);
  }
  return qps;
}

}  // namespace sloshdock::mpc
