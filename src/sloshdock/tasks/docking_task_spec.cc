#include "sloshdock/tasks/docking_task_spec.h"

#include <cmath>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"
#include "sloshdock/tasks/velocity_command_fields.h"

namespace sloshdock::tasks {

const char* TaskName(DockingTaskKind kind) {
  switch (kind) {
    case DockingTaskKind::kStandalone: return "docking";
    case DockingTaskKind::kMpcGuided: return "docking_mpc";
    case DockingTaskKind::kResidual: return "docking_residual";
  }
  return "docking";
}

const char* ToString(DockingActionMode mode) {
  return mode == DockingActionMode::kWrench ? "wrench" : "velocity";
}

const char* ToString(TaskMode mode) { return mode == TaskMode::kTrain ? "train" : "test"; }

dynamics::TankerSpec DockingVehicle(const DockingTaskSpec& spec, double fill,
                                    const Eigen::Vector3d& slosh_scales) {
  dynamics::TankerSpec vehicle = spec.tanker;
  vehicle.slosh.fill = fill;
  vehicle.slosh.slosh_mass_scale = slosh_scales(0);
  vehicle.slosh.length_scale = slosh_scales(1);
  vehicle.slosh.damping_scale = slosh_scales(2);
  return vehicle;
}

dynamics::DockingScenarioSpec DockingTaskScenario(const DockingTaskSpec& spec) {
  dynamics::DockingScenarioSpec scenario = spec.scenario;
  scenario.time_limit = spec.mode == TaskMode::kTrain ? spec.train_time_limit : spec.test_time_limit;
  return scenario;
}

DockingTaskSpec DefaultDockingTaskSpec(DockingTaskKind kind) {
  DockingTaskSpec spec;
  spec.kind = kind;
  // The slosh model that best matches CFD on replays it was not fitted to
  // (results/cfd/validation.md).
  spec.tanker.slosh.table_path = dynamics::kCfdTableName;
  // It misses the validation's target at every fill, so training randomises it per episode over
  // the spread of the best fits on the held-out replays (results/cfd/validation.md: m1/mL 0.82-1.53,
  // L1/R 0.83-1.22, the damping mostly 0.4-2.6 times the calibration's).
  spec.slosh_mass_scale = Eigen::Vector2d(0.8, 1.5);
  spec.slosh_length_scale = Eigen::Vector2d(0.8, 1.25);
  spec.slosh_damping_scale = Eigen::Vector2d(0.4, 2.5);
  if (kind != DockingTaskKind::kResidual) spec.reward.penalty_saturation = 50.0;
  // No income for loitering (docking_reward.h): the bonuses as potential-based shaping, a
  // docking bonus that falls with time, a precision bonus, a cost per step and one per
  // newton-second.
  spec.reward.bonus_form = DockingBonusForm::kPotential;
  spec.reward.docking_time_bonus = 5000.0;
  spec.reward.time_penalty = 1.0;
  spec.reward.impulse = 1.0;
  spec.reward.precision_bonus = 5000.0;
  // Standalone RL flies the hierarchical action (velocity_command_loop.h) and discounts over
  // the whole approach: an agent 100 m out needs about 600 s to dock, and at the paper's
  // 0.98-0.99 the docking bonus is 0.99^600 = 0.2 % of itself from there.
  if (kind == DockingTaskKind::kStandalone) {
    spec.action_mode = DockingActionMode::kVelocity;
    spec.reward.shaping_discount = 0.999;
    // And it learns without guidance, so its starts move out from the port over the first half
    // of training (docking_curriculum.h).
    spec.curriculum_fraction = 0.5;
    spec.reward.approach_potential = 100.0;
  }
  // The residual task corrects the MPC-only controller itself (the fuel-optimal guidance),
  // within 5 % of each axis limit: the guidance's transfer, whose first stage lasts 20 s, does
  // not reject a constant force along W well
  // (DockingTask.ResidualWithAConstantFullCorrectionMostlyDocks). Its fuel term is 10 per N s:
  // at 1, the agent learned corrections that tripled MPC-only's fuel. The measurements:
  // docs/tasks.md, "Docking tasks".
  if (kind == DockingTaskKind::kResidual) {
    spec.residual_fraction = 0.05;
    spec.reward.impulse = 10.0;
  }
  // The MPC-guided agent's wrench finer near zero (WrenchFromShapedAction): at 1 SAC-MPC did not
  // dock precisely at 10-30 % fill and PPO-MPC almost never did; at 3 both dock precisely at
  // every fill (docs/tasks.md, "MPC guidance and the wrench map").
  if (kind == DockingTaskKind::kMpcGuided) spec.wrench_exponent = 3.0;
  return spec;
}

void PinPreShapingTaskDefaults(DockingTaskSpec* spec) {
  PinPreShapingRewardDefaults(&spec->reward);
  spec->action_mode = DockingActionMode::kWrench;
  spec->residual_deadband = 0.0;
  spec->wrench_exponent = 1.0;
}

bool RandomizesSlosh(const DockingTaskSpec& spec) {
  if (spec.mode != TaskMode::kTrain) return false;
  for (const auto& [name, range] : SloshScaleRanges(spec)) {
    if (*range != Eigen::Vector2d::Ones()) return true;
  }
  return false;
}

namespace {

// The factors a slosh scale range's ends may take; its high end is also at least its low end.
constexpr double kSloshScaleMin = 0.05;
constexpr double kSloshScaleMax = 20.0;

// The fields of the `task` section, in the order of its resolved YAML (the checks between fields
// are plain code in ValidateDockingTaskSpec).
template <class Fields>
void VisitDockingTaskFields(Fields& f, DockingTaskSpec& s) {
  f.Section("task", [&] {
    f.Choice("mode", &s.mode, {{"train", TaskMode::kTrain}, {"test", TaskMode::kTest}});
    f.Number("fill", &s.fill, Allowed::Any());  // 0 or in (0, 1), checked after the walk
    f.Number("fill_min", &s.fill_min, Allowed::InOpen(0.0, 1.0));
    f.Number("fill_max", &s.fill_max, Allowed::Any());  // in [fill_min, 1), after the walk
    f.Number("train_time_limit", &s.train_time_limit, Allowed::In(1.0, 1e6));
    f.Number("test_time_limit", &s.test_time_limit, Allowed::In(1.0, 1e6));
    f.Flag("observe_slosh_loads", &s.observe_slosh_loads);
    f.Flag("observe_pendulum", &s.observe_pendulum);
    f.Number("residual_fraction", &s.residual_fraction, Allowed::In(0.0, 1.0));
    f.Number("residual_taper_distance", &s.residual_taper_distance, Allowed::In(0.0, 1e4));
    f.Number("residual_off_distance", &s.residual_off_distance, Allowed::Any());  // below the taper distance, after the walk
    f.Number("residual_deadband", &s.residual_deadband, Allowed::In(0.0, 0.95));
    f.Choice("action_mode", &s.action_mode,
             {{"wrench", DockingActionMode::kWrench}, {"velocity", DockingActionMode::kVelocity}});
    f.Number("wrench_exponent", &s.wrench_exponent, Allowed::In(1.0, 4.0));
    VisitVelocityCommandFields(f, s.velocity);
    f.Number("curriculum_fraction", &s.curriculum_fraction, Allowed::In(0.0, 100.0));
    f.Number("curriculum_start_scale", &s.curriculum_start_scale, Allowed::InLeftOpen(0.0, 1.0));
    for (const auto& [name, range] : SloshScaleRanges(s)) {
      f.List(name, range->data(), 2, Allowed::In(kSloshScaleMin, kSloshScaleMax), NumberStyle::kDigits17);
    }
  });
}

}  // namespace

void ValidateDockingTaskSpec(const DockingTaskSpec& s) {
  // A slosh range's high end against its low end, when that is valid (else the walk names the
  // low end): before the walk, so that a high end below 0.05 too is named against the low end.
  for (const auto& [name, range] : SloshScaleRanges(s)) {
    const double low = (*range)(0);
    if (low >= kSloshScaleMin && low <= kSloshScaleMax) {
      RequireInRange(std::string("task.") + name + "[1]", (*range)(1), low, kSloshScaleMax);
    }
  }
  ValidateSpecFields(s, [](auto& f, DockingTaskSpec& s) { VisitDockingTaskFields(f, s); });
  // The fields bounded by another (Allowed::Any in the walk).
  if (s.fill != 0.0) RequireInOpenRange("task.fill", s.fill, 0.0, 1.0);
  RequireInRange("task.fill_max", s.fill_max, s.fill_min, 1.0);
  if (!(s.fill_max < 1.0)) ThrowOutOfRange("task.fill_max", s.fill_max, "[task.fill_min, 1)");
  if (s.residual_taper_distance > 0.0 &&
      !(s.residual_off_distance >= 0.0 && s.residual_off_distance < s.residual_taper_distance)) {
    ThrowOutOfRange("task.residual_off_distance", s.residual_off_distance,
                    "[0, task.residual_taper_distance)");
  }
  RequireFinite("task.residual_off_distance", s.residual_off_distance);
  if (s.action_mode == DockingActionMode::kVelocity && s.kind != DockingTaskKind::kStandalone) {
    throw InputError(std::string("task.action_mode: 'velocity' is for task 'docking' only (task '") +
                     TaskName(s.kind) + "' flies the MPC's wrench); allowed here: wrench");
  }
  if (s.wrench_exponent != 1.0 &&
      (s.kind == DockingTaskKind::kResidual || s.action_mode == DockingActionMode::kVelocity)) {
    throw InputError("task.wrench_exponent: " + FormatNumber(s.wrench_exponent) +
                     " shapes the wrench action of 'docking' and 'docking_mpc' only (this task's action is " +
                     (s.kind == DockingTaskKind::kResidual ? "a correction" : "a velocity") +
                     "); allowed here: 1");
  }
  ValidateDockingScenarioSpec(s.scenario);
  mpc::ValidateMpcSpec(s.mpc);
  mpc::ValidateAttitudeTrackerSpec(s.attitude);
  ValidateDockingRewardWeights(s.reward);
  dynamics::ValidateFaultsSpec(s.faults);
  fdir::ValidateThrusterFdirSpec(s.fdir);
  // The vehicle is validated by BuildTankerModel (with the episode's fill).
  dynamics::TankerSpec probe = s.tanker;
  probe.slosh.fill = s.fill != 0.0 ? s.fill : s.fill_min;
  dynamics::BuildTankerModel(probe);
}

void ReadDockingTaskSpec(const ConfigNode& root, DockingTaskSpec* s,
                         const std::string& config_folder) {
  ReadSpecFields(root, s, [](auto& f, DockingTaskSpec& s) { VisitDockingTaskFields(f, s); });
  dynamics::ReadTankerSpec(root, &s->tanker, config_folder);
  dynamics::ReadDockingScenarioSpec(root, &s->scenario);
  mpc::ReadMpcSpec(root, &s->mpc);
  mpc::ReadAttitudeTrackerSpec(root, &s->attitude);
  ReadDockingRewardWeights(root, &s->reward);
  dynamics::ReadFaultsSpec(root, &s->faults, config_folder);
  fdir::ReadThrusterFdirSpec(root, &s->fdir);
  ValidateDockingTaskSpec(*s);
}

std::string DockingTaskSpecToYaml(const DockingTaskSpec& spec) {
  DockingTaskSpec s = spec;
  SpecYamlWriter writer;
  VisitDockingTaskFields(writer, s);
  return std::string("# ") + TaskName(s.kind) + " task, resolved\n" + writer.text() +
         dynamics::TankerSpecToYaml(s.tanker) + dynamics::DockingScenarioSpecToYaml(s.scenario) +
         mpc::MpcSpecToYaml(s.mpc, s.attitude) + DockingRewardWeightsToYaml(s.reward) +
         (dynamics::AnyFault(s.faults) ? dynamics::FaultsSpecToYaml(s.faults) : std::string()) +
         fdir::ThrusterFdirSpecToYamlUnlessDefault(s.fdir);
}

}  // namespace sloshdock::tasks
