#include "sloshdock/tasks/docking_task.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/state_archive.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/dynamics/tanker/tanker_config.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/tasks/docking_curriculum.h"

namespace sloshdock::tasks {

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr int kBaseObservation = 25;   // up to and including the slosh loads
constexpr int kPendulumObservation = 6;
constexpr int kMpcObservation = 21;

// Info values besides the reward terms, in this order after "success", "outcome" and the
// reward terms.
const std::vector<std::string>& MetricInfoNames() {
  static const std::vector<std::string> names = {
      "position_error",      "lateral_misalignment", "closing_speed", "lateral_speed",
      "attitude_error_deg",  "rate_deg_s",           "impulse",       "control_effort",
      "slosh_force_norm",    "violation",            "fill",          "planner_iterations"};
  return names;
}

bool UsesMpc(DockingTaskKind kind) { return kind != DockingTaskKind::kStandalone; }

}  // namespace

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

double ResidualBound(const DockingTaskSpec& spec, double port_distance) {
  if (!(spec.residual_taper_distance > 0.0)) return spec.residual_fraction;
  const double span = spec.residual_taper_distance - spec.residual_off_distance;
  return spec.residual_fraction *
         std::clamp((port_distance - spec.residual_off_distance) / span, 0.0, 1.0);
}

Eigen::Matrix<double, 6, 1> ResidualDeadband(const DockingTaskSpec& spec, const Eigen::Matrix<double, 6, 1>& action) {
  const double d = spec.residual_deadband;
  Eigen::Matrix<double, 6, 1> out;
  for (int i = 0; i < 6; ++i) {
    const double a = std::clamp(action[i], -1.0, 1.0);
    const double excess = std::max(0.0, std::abs(a) - d) / (1.0 - d);
    out[i] = a < 0.0 ? -excess : excess;
  }
  return out;
}

namespace {

Eigen::Matrix<double, 6, 1> SignedPower(const Eigen::Matrix<double, 6, 1>& x, double exponent) {
  Eigen::Matrix<double, 6, 1> out;
  for (int i = 0; i < 6; ++i) {
    const double v = std::clamp(x[i], -1.0, 1.0);
    const double magnitude = exponent == 1.0 ? std::abs(v) : portable::Pow(std::abs(v), exponent);
    out[i] = v < 0.0 ? -magnitude : magnitude;
  }
  return out;
}

}  // namespace

Eigen::Matrix<double, 6, 1> WrenchFromShapedAction(double exponent, const Eigen::Matrix<double, 6, 1>& action) {
  return SignedPower(action, exponent);
}

Eigen::Matrix<double, 6, 1> ShapedActionForWrench(double exponent, const Eigen::Matrix<double, 6, 1>& wrench) {
  return SignedPower(wrench, 1.0 / exponent);
}

namespace {

// The slosh randomisation's ranges by key, in draw order (m1, L1, damping), of a spec or a const
// spec.
template <typename Spec>
auto SloshScaleRanges(Spec& s) {
  using Range = decltype(&s.slosh_mass_scale);
  return std::array<std::pair<const char*, Range>, 3>{{{"slosh_mass_scale", &s.slosh_mass_scale},
                                                       {"slosh_length_scale", &s.slosh_length_scale},
                                                       {"slosh_damping_scale", &s.slosh_damping_scale}}};
}

}  // namespace

bool RandomizesSlosh(const DockingTaskSpec& spec) {
  if (spec.mode != TaskMode::kTrain) return false;
  for (const auto& [name, range] : SloshScaleRanges(spec)) {
    if (*range != Eigen::Vector2d::Ones()) return true;
  }
  return false;
}

void ValidateDockingTaskSpec(const DockingTaskSpec& s) {
  for (const auto& [name, range] : SloshScaleRanges(s)) {
    RequireInRange(std::string("task.") + name + "[0]", (*range)(0), 0.05, 20.0);
    RequireInRange(std::string("task.") + name + "[1]", (*range)(1), (*range)(0), 20.0);
  }
  RequireInRange("task.residual_deadband", s.residual_deadband, 0.0, 0.95);
  if (s.fill != 0.0) RequireInOpenRange("task.fill", s.fill, 0.0, 1.0);
  RequireInOpenRange("task.fill_min", s.fill_min, 0.0, 1.0);
  RequireInRange("task.fill_max", s.fill_max, s.fill_min, 1.0);
  if (!(s.fill_max < 1.0)) ThrowOutOfRange("task.fill_max", s.fill_max, "[task.fill_min, 1)");
  RequireInRange("task.train_time_limit", s.train_time_limit, 1.0, 1e6);
  RequireInRange("task.test_time_limit", s.test_time_limit, 1.0, 1e6);
  RequireInRange("task.residual_fraction", s.residual_fraction, 0.0, 1.0);
  RequireInRange("task.residual_taper_distance", s.residual_taper_distance, 0.0, 1e4);
  if (s.residual_taper_distance > 0.0 &&
      !(s.residual_off_distance >= 0.0 && s.residual_off_distance < s.residual_taper_distance)) {
    ThrowOutOfRange("task.residual_off_distance", s.residual_off_distance,
                    "[0, task.residual_taper_distance)");
  }
  if (s.action_mode == DockingActionMode::kVelocity && s.kind != DockingTaskKind::kStandalone) {
    throw InputError(std::string("task.action_mode: 'velocity' is for task 'docking' only (task '") +
                     TaskName(s.kind) + "' flies the MPC's wrench); allowed here: wrench");
  }
  ValidateVelocityCommandSpec(s.velocity);
  RequireInRange("task.wrench_exponent", s.wrench_exponent, 1.0, 4.0);
  if (s.wrench_exponent != 1.0 &&
      (s.kind == DockingTaskKind::kResidual || s.action_mode == DockingActionMode::kVelocity)) {
    throw InputError("task.wrench_exponent: " + FormatNumber(s.wrench_exponent) +
                     " shapes the wrench action of 'docking' and 'docking_mpc' only (this task's action is " +
                     (s.kind == DockingTaskKind::kResidual ? "a correction" : "a velocity") +
                     "); allowed here: 1");
  }
  RequireInRange("task.curriculum_fraction", s.curriculum_fraction, 0.0, 100.0);
  if (!(s.curriculum_start_scale > 0.0 && s.curriculum_start_scale <= 1.0)) {
    ThrowOutOfRange("task.curriculum_start_scale", s.curriculum_start_scale, "(0, 1]");
  }
  ValidateDockingScenarioSpec(s.scenario);
  mpc::ValidateMpcSpec(s.mpc);
  mpc::ValidateAttitudeTrackerSpec(s.attitude);
  ValidateDockingRewardWeights(s.reward);
  dynamics::ValidateFaultsSpec(s.faults);
  // The vehicle is validated by BuildTankerModel (with the episode's fill).
  dynamics::TankerSpec probe = s.tanker;
  probe.slosh.fill = s.fill != 0.0 ? s.fill : s.fill_min;
  dynamics::BuildTankerModel(probe);
}

void ReadDockingTaskSpec(const ConfigNode& root, DockingTaskSpec* s,
                         const std::string& config_folder) {
  if (root.Has("task")) {
    const ConfigNode n = root.Child("task");
    std::string mode = ToString(s->mode);
    n.ReadChoice("mode", {"train", "test"}, &mode);
    s->mode = mode == "train" ? TaskMode::kTrain : TaskMode::kTest;
    n.Read("fill", &s->fill);
    n.Read("fill_min", &s->fill_min);
    n.Read("fill_max", &s->fill_max);
    n.Read("train_time_limit", &s->train_time_limit);
    n.Read("test_time_limit", &s->test_time_limit);
    n.Read("observe_slosh_loads", &s->observe_slosh_loads);
    n.Read("observe_pendulum", &s->observe_pendulum);
    n.Read("residual_fraction", &s->residual_fraction);
    n.Read("residual_taper_distance", &s->residual_taper_distance);
    n.Read("residual_off_distance", &s->residual_off_distance);
    n.Read("residual_deadband", &s->residual_deadband);
    std::string action_mode = ToString(s->action_mode);
    n.ReadChoice("action_mode", {"wrench", "velocity"}, &action_mode);
    s->action_mode = action_mode == "wrench" ? DockingActionMode::kWrench : DockingActionMode::kVelocity;
    n.Read("wrench_exponent", &s->wrench_exponent);
    n.Read("velocity_speed_limit", &s->velocity.speed_limit);
    n.Read("velocity_exponent", &s->velocity.exponent);
    n.Read("velocity_gain", &s->velocity.gain);
    n.Read("velocity_governor_margin", &s->velocity.governor_margin);
    n.Read("velocity_governor_ramp", &s->velocity.governor_ramp);
    n.Read("velocity_gate_cone", &s->velocity.gate_cone);
    n.Read("velocity_gate_margin", &s->velocity.gate_margin);
    n.Read("velocity_gate_floor", &s->velocity.gate_floor);
    n.Read("velocity_zone_ramp", &s->velocity.zone_ramp);
    n.Read("velocity_zone_margin", &s->velocity.zone_margin);
    n.Read("curriculum_fraction", &s->curriculum_fraction);
    n.Read("curriculum_start_scale", &s->curriculum_start_scale);
    for (const auto& [name, range] : SloshScaleRanges(*s)) {
      Eigen::VectorXd value = *range;
      n.ReadVector(name, 2, &value);
      *range = value;
    }
  }
  dynamics::ReadTankerSpec(root, &s->tanker, config_folder);
  dynamics::ReadDockingScenarioSpec(root, &s->scenario);
  mpc::ReadMpcSpec(root, &s->mpc);
  mpc::ReadAttitudeTrackerSpec(root, &s->attitude);
  ReadDockingRewardWeights(root, &s->reward);
  dynamics::ReadFaultsSpec(root, &s->faults, config_folder);
  ValidateDockingTaskSpec(*s);
}

std::string DockingTaskSpecToYaml(const DockingTaskSpec& s) {
  std::ostringstream out;
  out.precision(17);
  out << "# " << TaskName(s.kind) << " task, resolved\n"
      << "task:\n"
      << "  mode: " << ToString(s.mode) << "\n"
      << "  fill: " << s.fill << "\n"
      << "  fill_min: " << s.fill_min << "\n"
      << "  fill_max: " << s.fill_max << "\n"
      << "  train_time_limit: " << s.train_time_limit << "\n"
      << "  test_time_limit: " << s.test_time_limit << "\n"
      << "  observe_slosh_loads: " << (s.observe_slosh_loads ? "true" : "false") << "\n"
      << "  observe_pendulum: " << (s.observe_pendulum ? "true" : "false") << "\n"
      << "  residual_fraction: " << s.residual_fraction << "\n"
      << "  residual_taper_distance: " << s.residual_taper_distance << "\n"
      << "  residual_off_distance: " << s.residual_off_distance << "\n"
      << "  residual_deadband: " << s.residual_deadband << "\n"
      << "  action_mode: " << ToString(s.action_mode) << "\n"
      << "  wrench_exponent: " << s.wrench_exponent << "\n"
      << "  velocity_speed_limit: " << s.velocity.speed_limit << "\n"
      << "  velocity_exponent: " << s.velocity.exponent << "\n"
      << "  velocity_gain: " << s.velocity.gain << "\n"
      << "  velocity_governor_margin: " << s.velocity.governor_margin << "\n"
      << "  velocity_governor_ramp: " << s.velocity.governor_ramp << "\n"
      << "  velocity_gate_cone: " << s.velocity.gate_cone << "\n"
      << "  velocity_gate_margin: " << s.velocity.gate_margin << "\n"
      << "  velocity_gate_floor: " << s.velocity.gate_floor << "\n"
      << "  velocity_zone_ramp: " << s.velocity.zone_ramp << "\n"
      << "  velocity_zone_margin: " << s.velocity.zone_margin << "\n"
      << "  curriculum_fraction: " << s.curriculum_fraction << "\n"
      << "  curriculum_start_scale: " << s.curriculum_start_scale << "\n";
  for (const auto& [name, range] : SloshScaleRanges(s)) {
    out << "  " << name << ": [" << (*range)(0) << ", " << (*range)(1) << "]\n";
  }
  return out.str() + dynamics::TankerSpecToYaml(s.tanker) +
         dynamics::DockingScenarioSpecToYaml(s.scenario) + mpc::MpcSpecToYaml(s.mpc, s.attitude) +
         DockingRewardWeightsToYaml(s.reward) +
         (dynamics::AnyFault(s.faults) ? dynamics::FaultsSpecToYaml(s.faults) : std::string());
}

DockingTask::DockingTask(const DockingTaskSpec& spec)
    : spec_(spec),
      attitude_reference_(spec.attitude),
      monitor_(spec.scenario, 0.0, 1.0, 1.0) {
  ValidateDockingTaskSpec(spec_);
  time_limit_ = spec_.mode == TaskMode::kTrain ? spec_.train_time_limit : spec_.test_time_limit;
  scenario_ = spec_.scenario;
  scenario_.time_limit = time_limit_;
  const double dt = spec_.tanker.integrator.control_step;
  max_episode_steps_ = static_cast<int>(std::ceil(time_limit_ / dt - 1e-9));

  // Spaces and names.
  observation_dim_ = kBaseObservation + (spec_.observe_pendulum ? kPendulumObservation : 0) +
                     (UsesMpc(spec_.kind) ? kMpcObservation : 0);
  const double inf = std::numeric_limits<double>::infinity();
  observation_space_.low = Eigen::VectorXd::Constant(observation_dim_, -inf);
  observation_space_.high = Eigen::VectorXd::Constant(observation_dim_, inf);
  const int action_dim = spec_.action_mode == DockingActionMode::kVelocity ? 3 : 6;
  action_space_.low = Eigen::VectorXd::Constant(action_dim, -1.0);
  action_space_.high = Eigen::VectorXd::Constant(action_dim, 1.0);
  info_names_ = {"success", "outcome"};
  for (const std::string& term : DockingRewardTermNames()) info_names_.push_back(term);
  for (const std::string& metric : MetricInfoNames()) info_names_.push_back(metric);

  // A model and controller exist from the start (for the fixed fill or the lowest one).
  BuildForFill(spec_.fill != 0.0 ? spec_.fill : spec_.fill_min);
}

void DockingTask::BuildForFill(double fill, const Eigen::Vector3d& slosh_scales) {
  // The same fill (a fixed-fill task): the model stays; the controller starts a fresh plan.
  if (model_ && fill == fill_ && slosh_scales == slosh_scales_) {
    if (controller_) controller_->Reset(state_);
    return;
  }
  dynamics::TankerSpec vehicle = spec_.tanker;
  vehicle.slosh.fill = fill;
  vehicle.slosh.slosh_mass_scale = slosh_scales(0);
  vehicle.slosh.length_scale = slosh_scales(1);
  vehicle.slosh.damping_scale = slosh_scales(2);
  fill_ = fill;
  slosh_scales_ = slosh_scales;
  controller_.reset();
  velocity_loop_.reset();
  model_ = std::make_unique<dynamics::TankerModel>(dynamics::BuildTankerModel(vehicle));
  truth_model_.reset();
  if (dynamics::AnyTruthFault(spec_.faults)) {
    truth_model_ = std::make_unique<dynamics::TankerModel>(dynamics::BuildTruthTankerModel(vehicle, spec_.faults));
  }
  if (spec_.action_mode == DockingActionMode::kVelocity) {
    velocity_loop_ = std::make_unique<VelocityCommandLoop>(spec_.velocity, spec_.attitude, *model_);
  }
  monitor_ = dynamics::DockingMonitor(scenario_, model_->orbit.mean_motion,
                                      model_->spec.integrator.control_step, time_limit_);
  if (UsesMpc(spec_.kind)) {
    controller_ = std::make_unique<mpc::MpcDockingController>(spec_.mpc, spec_.attitude, scenario_,
                                                              *model_);
  }
}

void DockingTask::SetTrainingProgress(double progress) {
  training_progress_ = std::clamp(progress, 0.0, 1.0);
}

int DockingTask::InfoIndex(const std::string& info_name) const {
  const auto it = std::find(info_names_.begin(), info_names_.end(), info_name);
  SLOSHDOCK_ASSERT(it != info_names_.end(), "unknown docking info name");
  return static_cast<int>(it - info_names_.begin());
}

void DockingTask::Reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXd> observation) {
  SLOSHDOCK_ASSERT(observation.size() == observation_dim_, "docking observation size");
  if (seed.has_value()) rng_ = Rng(*seed);
  // The start state first (as `sloshdock dock` draws it), then the fill.
  // In training, at the curriculum's level (docking_curriculum.h; at 1, the full region: the
  // bounds scaled by exactly 1 and the position left alone).
  const double scale = spec_.mode == TaskMode::kTrain
                           ? CurriculumScale(spec_.curriculum_start_scale, spec_.curriculum_fraction, training_progress_)
                           : 1.0;
  dynamics::TankerState start =
      dynamics::SampleDockingInitialState(CurriculumScenario(scenario_, scale), model_->orbit.mean_motion, &rng_);
  ApplyCurriculumScale(scenario_, scale, &start);
  const double fill = spec_.fill != 0.0 ? spec_.fill : rng_.Uniform(spec_.fill_min, spec_.fill_max);
  // Then the slosh scales, when randomised (log-uniform in each range).
  Eigen::Vector3d scales = Eigen::Vector3d::Ones();
  if (RandomizesSlosh(spec_)) {
    int k = 0;
    for (const auto& [name, range] : SloshScaleRanges(spec_)) {
      scales(k++) = portable::Exp(rng_.Uniform(portable::Log((*range)(0)), portable::Log((*range)(1))));
    }
  }
  BuildForFill(fill, scales);
  // The navigation errors' own generator, from the episode seed (as `dock` draws them for the
  // MPC-only controller), else from the task's stream.
  if (dynamics::AnyNavigationError(spec_.faults.navigation)) {
    navigation_ = dynamics::NavigationErrors(spec_.faults.navigation, seed.has_value() ? *seed : rng_.NextU64());
  }
  state_ = start;
  measured_ = navigation_.Measure(state_);
  step_output_ = dynamics::TankerStepOutput();
  previous_action_.setZero();
  elapsed_steps_ = 0;
  episode_running_ = true;
  monitor_.Reset(state_);
  attitude_reference_ = mpc::AttitudeReference(spec_.attitude);
  PrepareReference();
  WriteObservation(observation);
}

void DockingTask::PrepareReference() {
  planner_iterations_ = 0;
  if (!controller_) return;
  mpc::Vector6 measured;
  measured << measured_.r_rsw, measured_.v_rsw;
  const bool replan = controller_->planner().ReplanDue(measured_.time, measured);
  const long iterations_before = controller_->planner().stats().total_iterations;
  mpc_wrench_ = controller_->Act(measured_);
  planner_iterations_ = static_cast<int>(controller_->planner().stats().total_iterations - iterations_before);
  if (replan) {
    const Eigen::Quaterniond q_dock = dynamics::DockingAttitude();
    const Eigen::Vector3d theta = mpc::AttitudeErrorVector(q_dock, measured_.q_rsw_body);
    const Eigen::Vector3d w_rel = dynamics::BodyRateRelativeToRsw(
        measured_.q_rsw_body.toRotationMatrix(), measured_.w_body, model_->orbit.mean_motion);
    attitude_reference_.Plan(measured_.time, theta, w_rel);
  }
}

StepOutcome DockingTask::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                              Eigen::Ref<Eigen::VectorXd> observation,
                              Eigen::Ref<Eigen::VectorXd> info) {
  SLOSHDOCK_ASSERT(action.size() == action_space_.dim(), "docking action size");
  SLOSHDOCK_ASSERT(observation.size() == observation_dim_, "docking observation size");
  SLOSHDOCK_ASSERT(info.size() == static_cast<Eigen::Index>(info_names_.size()), "docking info size");
  SLOSHDOCK_ASSERT(episode_running_, "docking Step() before Reset() or after the episode ended");
  for (int i = 0; i < action.size(); ++i) {
    if (std::isnan(action[i])) {
      throw InputError("action[" + std::to_string(i) + "] of task '" + name() + "' is NaN");
    }
  }
  const dynamics::TankerModel& model = *model_;
  const double dt = model.spec.integrator.control_step;
  const double n = model.orbit.mean_motion;
  const Eigen::Quaterniond q_dock = dynamics::DockingAttitude();

  // Action -> wrench. Residual: the MPC-only wrench plus the bounded correction; the control
  // penalty is on the whole applied wrench, normalised (it pays for every newton).
  Eigen::Matrix<double, 6, 1> a = Eigen::Matrix<double, 6, 1>::Zero();
  a.head(action.size()) = action.cwiseMax(-1.0).cwiseMin(1.0);
  const dynamics::TankerWrench& limits = model.thrusters.wrench_limit;
  // Velocity action: the inner loop's wrench, likewise penalised as applied.
  dynamics::TankerWrench command;
  const bool action_is_wrench = !velocity_loop_ && spec_.kind != DockingTaskKind::kResidual;
  if (velocity_loop_) {
    command = velocity_loop_->Wrench(
        measured_, ShieldedVelocity(spec_.velocity, scenario_, measured_.r_rsw, CommandedVelocity(spec_.velocity, a.head<3>())));
  } else if (spec_.kind == DockingTaskKind::kResidual) {
    // The taper by the port distance as navigated (the truth's without navigation errors).
    const double port_distance = navigation_.active()
                                     ? dynamics::ComputeDockingErrors(scenario_, measured_, n).position
                                     : monitor_.last_errors().position;
    command = mpc_wrench_ + ResidualBound(spec_, port_distance) *
                                dynamics::TankerWrenchFromAction(model, ResidualDeadband(spec_, a));
  } else {
    command = dynamics::TankerWrenchFromAction(
        model, spec_.wrench_exponent == 1.0 ? a : WrenchFromShapedAction(spec_.wrench_exponent, a));
  }
  const Eigen::Matrix<double, 6, 1> normalised_command =
      action_is_wrench && spec_.wrench_exponent == 1.0
          ? a
          : Eigen::Matrix<double, 6, 1>(command.cwiseQuotient(limits).cwiseMax(-1.0).cwiseMin(1.0));

  // Reference over the step (the plan valid now, at the step's two ends).
  const KinematicSample agent_before = AgentKinematics(state_, q_dock, n);
  mpc::Vector6 s_hat_before = mpc::Vector6::Zero(), s_hat_after = mpc::Vector6::Zero(), unused;
  mpc::AttitudeReferenceSample attitude_before, attitude_after;
  if (controller_) {
    controller_->planner().Reference(state_.time, &s_hat_before, &unused);
    controller_->planner().Reference(state_.time + dt, &s_hat_after, &unused);
    attitude_reference_.Evaluate(state_.time, &attitude_before);
    attitude_reference_.Evaluate(state_.time + dt, &attitude_after);
  }

  // Physics and the judgement (the errors and time before the step for the shaping).
  const dynamics::DockingErrors errors_before = monitor_.last_errors();
  const double time_before = monitor_.metrics().elapsed_time;
  dynamics::StepTanker(truth_model(), command, &state_, &step_output_);
  measured_ = navigation_.Measure(state_);
  ++elapsed_steps_;
  const bool violated_before = monitor_.metrics().violated;
  const dynamics::DockingOutcome outcome = monitor_.Update(state_, step_output_);
  const dynamics::DockingErrors& errors = monitor_.last_errors();

  // Reward (eq. 15, and eq. 16 for the MPC kinds) on the new state.
  DockingRewardInputs inputs;
  inputs.action = normalised_command;
  inputs.impulse = step_output_.pwm.impulse;
  inputs.position_error = errors.position;
  inputs.attitude_error = errors.attitude;
  inputs.time_in_episode = monitor_.metrics().elapsed_time;
  inputs.episode_duration = time_limit_;
  inputs.previous_position_error = errors_before.position;
  inputs.previous_attitude_error = errors_before.attitude;
  inputs.previous_time_in_episode = time_before;
  inputs.lateral_offset = errors.lateral_misalignment;
  inputs.previous_lateral_offset = errors_before.lateral_misalignment;
  inputs.slosh_force = step_output_.slosh_mean.force_body;
  inputs.slosh_torque = step_output_.slosh_mean.torque_body;
  if (controller_) {
    inputs.tracking = true;
    inputs.agent = MeanRates(agent_before, AgentKinematics(state_, q_dock, n), dt);
    inputs.reference = MeanRates(ReferenceKinematics(s_hat_before, attitude_before),
                                 ReferenceKinematics(s_hat_after, attitude_after), dt);
  }
  // The failure penalty is charged once, at the step that made the episode a failure: the
  // first constraint violation (a speed-limit breach lets the episode go on, but it can no
  // longer succeed), else the failed end.
  if (outcome == dynamics::DockingOutcome::kDocked) {
    inputs.end = DockingStepEnd::kDocked;
    if (monitor_.metrics().docked_precisely) {
      inputs.precision_score = ContactPrecisionScore(scenario_.precision, monitor_.metrics().final_errors);
    }
  } else if (!violated_before && (dynamics::IsTerminal(outcome) || monitor_.metrics().violated)) {
    inputs.end = DockingStepEnd::kFailed;
  }
  DockingRewardTerms terms = ComputeDockingReward(spec_.reward, inputs);
  if (outcome == dynamics::DockingOutcome::kNonFinite) {
    // No term of a non-finite state is meaningful; only the failure is charged.
    terms = DockingRewardTerms();
    terms.terminal = terms.total = -spec_.reward.failure_penalty;
  }

  StepOutcome result;
  result.reward = terms.total;
  result.terminated = dynamics::IsTerminal(outcome);
  result.truncated = outcome == dynamics::DockingOutcome::kTimeLimit;
  previous_action_ = a;
  if (result.terminated || result.truncated) {
    episode_running_ = false;
    planner_iterations_ = 0;
  } else {
    PrepareReference();
  }

  // Info, then the observation for the next step.
  int i = 0;
  info[i++] = outcome == dynamics::DockingOutcome::kDocked ? 1.0 : 0.0;
  info[i++] = static_cast<double>(outcome);
  WriteDockingRewardTerms(terms, info.data() + i);
  i += kDockingRewardTermCount;
  info[i++] = errors.position;
  info[i++] = errors.lateral_misalignment;
  info[i++] = errors.closing_speed;
  info[i++] = errors.lateral_speed;
  info[i++] = errors.attitude / kDegree;
  info[i++] = errors.rate / kDegree;
  info[i++] = step_output_.pwm.impulse;
  info[i++] = monitor_.metrics().control_effort;
  info[i++] = step_output_.slosh_mean.force_body.norm();
  info[i++] = monitor_.last_violation().Max();
  info[i++] = fill_;
  info[i++] = planner_iterations_;
  WriteObservation(observation);
  return result;
}

int DockingTask::guide_action_offset() const {
  return spec_.kind == DockingTaskKind::kMpcGuided ? observation_dim_ - 6 : -1;
}

void DockingTask::WriteObservation(Eigen::Ref<Eigen::VectorXd> o) const {
  const dynamics::TankerModel& model = *model_;
  const Eigen::Quaterniond q_dock = dynamics::DockingAttitude();
  const Eigen::Matrix3d c_rsw_body = measured_.q_rsw_body.toRotationMatrix();
  const Eigen::Vector3d theta = mpc::AttitudeErrorVector(q_dock, measured_.q_rsw_body);
  int i = 0;
  o.segment<3>(i) = measured_.r_rsw - dynamics::DockedPosition(scenario_);
  i += 3;
  o.segment<3>(i) = measured_.v_rsw;
  i += 3;
  o.segment<3>(i) = theta;
  i += 3;
  o.segment<3>(i) = dynamics::BodyRateRelativeToRsw(c_rsw_body, measured_.w_body, model.orbit.mean_motion);
  i += 3;
  o[i++] = fill_;
  o.segment<6>(i) = previous_action_;
  i += 6;
  if (spec_.observe_slosh_loads) {
    o.segment<3>(i) = step_output_.slosh_mean.force_body;
    o.segment<3>(i + 3) = step_output_.slosh_mean.torque_body;
  } else {
    o.segment<6>(i).setZero();
  }
  i += 6;
  if (spec_.observe_pendulum) {
    o.segment<3>(i) = state_.pendulum_direction_body;
    o.segment<3>(i + 3) = dynamics::PendulumRelativeRate(state_);
    i += 6;
  }
  if (controller_) {
    mpc::Vector6 s_hat, s_hat_dot;
    controller_->planner().Reference(measured_.time, &s_hat, &s_hat_dot);
    mpc::AttitudeReferenceSample attitude;
    attitude_reference_.Evaluate(measured_.time, &attitude);
    o.segment<3>(i) = measured_.r_rsw - s_hat.head<3>();
    o.segment<3>(i + 3) = measured_.v_rsw - s_hat.tail<3>();
    o.segment<3>(i + 6) = theta - attitude.theta;
    o.segment<3>(i + 9) = c_rsw_body.transpose() * s_hat_dot.tail<3>();
    o.segment<3>(i + 12) = attitude.theta;
    const Eigen::Matrix<double, 6, 1> mpc_normalised = mpc_wrench_.cwiseQuotient(model.thrusters.wrench_limit);
    o.segment<6>(i + 15) = spec_.wrench_exponent == 1.0
                               ? mpc_normalised
                               : ShapedActionForWrench(spec_.wrench_exponent, mpc_normalised);
    i += kMpcObservation;
  }
  SLOSHDOCK_ASSERT(i == observation_dim_, "docking observation layout");
}

namespace {
constexpr char kStateTagPrefix[] = "docking-task-state:";
}

std::string DockingTask::SaveState() const {
  StateWriter out(std::string(kStateTagPrefix) + name());
  out.String(rng_.SaveState());
  out.Value(fill_);
  if (RandomizesSlosh(spec_)) out.Matrix(slosh_scales_);
  out.Value(state_.time);
  out.Matrix(state_.r_rsw);
  out.Matrix(state_.v_rsw);
  out.Quaternion(state_.q_rsw_body);
  out.Matrix(state_.w_body);
  out.Matrix(state_.pendulum_direction_body);
  out.Matrix(state_.pendulum_rate_body);
  out.Matrix(step_output_.slosh_mean.force_body);
  out.Matrix(step_output_.slosh_mean.torque_body);
  out.Value(step_output_.pwm.impulse);
  out.Matrix(previous_action_);
  out.Matrix(mpc_wrench_);
  out.Value(planner_iterations_);
  out.Value(elapsed_steps_);
  out.Value(episode_running_);
  monitor_.Save(&out);
  attitude_reference_.Save(&out);
  out.Value(controller_ != nullptr);
  if (controller_) controller_->Save(&out);
  // The navigation errors only when configured (the format of every other task is unchanged).
  if (dynamics::AnyNavigationError(spec_.faults.navigation)) {
    out.String(navigation_.SaveState());
    out.Matrix(measured_.r_rsw);
    out.Matrix(measured_.v_rsw);
    out.Quaternion(measured_.q_rsw_body);
    out.Matrix(measured_.w_body);
  }
  return out.bytes();
}

void DockingTask::LoadState(const std::string& bytes) {
  // Load into a fresh task and move it in, so that a bad string leaves this one unchanged.
  DockingTask loaded(spec_);
  StateReader in(bytes, std::string(kStateTagPrefix) + name());
  Rng rng(0);
  try {
    rng.LoadState(in.String("random generator"));
  } catch (const InputError&) {
    in.Fail("bad random generator state");
  }
  const double fill = in.Value<double>("fill");
  if (!(fill > 0.0 && fill < 1.0)) in.Fail("fill out of range");
  Eigen::Vector3d scales = Eigen::Vector3d::Ones();
  if (RandomizesSlosh(spec_)) {
    in.Matrix("slosh scales", &scales);
    if (!(scales.minCoeff() > 0.0 && scales.maxCoeff() < 1e3)) in.Fail("slosh scales out of range");
  }
  loaded.BuildForFill(fill, scales);
  loaded.rng_ = rng;
  dynamics::TankerState& s = loaded.state_;
  s.time = in.Value<double>("time");
  in.Matrix("position", &s.r_rsw);
  in.Matrix("velocity", &s.v_rsw);
  s.q_rsw_body = in.Quaternion("attitude");
  in.Matrix("body rate", &s.w_body);
  in.Matrix("pendulum direction", &s.pendulum_direction_body);
  in.Matrix("pendulum rate", &s.pendulum_rate_body);
  in.Matrix("slosh force", &loaded.step_output_.slosh_mean.force_body);
  in.Matrix("slosh torque", &loaded.step_output_.slosh_mean.torque_body);
  loaded.step_output_.pwm.impulse = in.Value<double>("impulse");
  in.Matrix("previous action", &loaded.previous_action_);
  in.Matrix("mpc wrench", &loaded.mpc_wrench_);
  loaded.planner_iterations_ = in.Value<int>("planner iterations");
  loaded.elapsed_steps_ = in.Value<int>("step count");
  loaded.episode_running_ = in.Value<bool>("running");
  loaded.monitor_.Load(&in);
  loaded.attitude_reference_.Load(&in);
  const bool has_controller = in.Value<bool>("controller flag");
  if (has_controller != (loaded.controller_ != nullptr)) in.Fail("controller presence differs");
  if (loaded.controller_) loaded.controller_->Load(&in);
  loaded.measured_ = loaded.state_;
  if (dynamics::AnyNavigationError(spec_.faults.navigation)) {
    try {
      loaded.navigation_.LoadState(in.String("navigation errors"));
    } catch (const InputError&) {
      in.Fail("bad navigation errors state");
    }
    in.Matrix("measured position", &loaded.measured_.r_rsw);
    in.Matrix("measured velocity", &loaded.measured_.v_rsw);
    loaded.measured_.q_rsw_body = in.Quaternion("measured attitude");
    in.Matrix("measured body rate", &loaded.measured_.w_body);
  }
  in.Finish();
  *this = std::move(loaded);
}

std::unique_ptr<Task> DockingTask::Clone() const {
  auto copy = std::make_unique<DockingTask>(spec_);
  copy->LoadState(SaveState());
  copy->training_progress_ = training_progress_;
  return copy;
}

}  // namespace sloshdock::tasks
