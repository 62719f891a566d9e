#include "sloshdock/tasks/docking_task.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/dynamics/attitude/attitude_kinematics.h"
#include "sloshdock/tasks/docking_curriculum.h"

namespace sloshdock::tasks {

namespace {

constexpr double kDegree = M_PI / 180.0;

// Info values besides the reward terms, in this order after "success", "outcome" and the
// reward terms.
const std::vector<std::string>& MetricInfoNames() {
  static const std::vector<std::string> names = {
      "position_error",      "lateral_misalignment", "closing_speed", "lateral_speed",
      "attitude_error_deg",  "rate_deg_s",           "impulse",       "control_effort",
      "slosh_force_norm",    "violation",            "fill",          "planner_iterations"};
  return names;
}

}  // namespace

DockingTask::DockingTask(const DockingTaskSpec& spec) : spec_(spec) {
  ValidateDockingTaskSpec(spec_);
  scenario_ = DockingTaskScenario(spec_);
  time_limit_ = scenario_.time_limit;
  const double dt = spec_.tanker.integrator.control_step;
  max_episode_steps_ = static_cast<int>(std::ceil(time_limit_ / dt - 1e-9));

  // Spaces and names.
  const int observation_dim = DockingObservationDim(spec_);
  const double inf = std::numeric_limits<double>::infinity();
  observation_space_.low = Eigen::VectorXd::Constant(observation_dim, -inf);
  observation_space_.high = Eigen::VectorXd::Constant(observation_dim, inf);
  const int action_dim = DockingActionDim(spec_);
  action_space_.low = Eigen::VectorXd::Constant(action_dim, -1.0);
  action_space_.high = Eigen::VectorXd::Constant(action_dim, 1.0);
  info_names_ = {"success", "outcome"};
  for (const std::string& term : DockingRewardTermNames()) info_names_.push_back(term);
  for (const std::string& metric : MetricInfoNames()) info_names_.push_back(metric);

  // An episode exists from the start (for the fixed fill or the lowest one).
  BuildForFill(spec_.fill != 0.0 ? spec_.fill : spec_.fill_min);
}

void DockingTask::BuildForFill(double fill, const Eigen::Vector3d& slosh_scales) {
  if (episode_ && fill == fill_ && slosh_scales == slosh_scales_) return;
  fill_ = fill;
  slosh_scales_ = slosh_scales;
  maps_.reset();
  episode_ = std::make_unique<DockingEpisode>(DockingVehicle(spec_, fill, slosh_scales), scenario_,
                                              spec_.faults, spec_.fdir);
  maps_ = std::make_unique<DockingAgentMaps>(spec_, scenario_, *episode_);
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
  SLOSHDOCK_ASSERT(observation.size() == observation_space_.dim(), "docking observation size");
  if (seed.has_value()) rng_ = Rng(*seed);
  // The start state first (as `sloshdock dock` draws it), then the fill.
  // In training, at the curriculum's level (docking_curriculum.h; at 1, the full region: the
  // bounds scaled by exactly 1 and the position left alone).
  const double scale = spec_.mode == TaskMode::kTrain
                           ? CurriculumScale(spec_.curriculum_start_scale, spec_.curriculum_fraction, training_progress_)
                           : 1.0;
  dynamics::TankerState start = dynamics::SampleDockingInitialState(
      CurriculumScenario(scenario_, scale), episode_->model().orbit.mean_motion, &rng_);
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
  // The episode's own draws (navigation errors, ranged fault times) from the episode seed (as
  // `dock` draws them for the MPC-only controller), else from the task's stream.
  std::uint64_t episode_seed = 0;
  if (dynamics::AnyNavigationError(spec_.faults.navigation) || dynamics::AnyDrawnThrusterFault(spec_.faults.thrusters)) {
    episode_seed = seed.has_value() ? *seed : rng_.NextU64();
  }
  episode_->Reset(start, episode_seed);
  elapsed_steps_ = 0;
  episode_running_ = true;
  maps_->Begin(*episode_);
  maps_->WriteObservation(*episode_, observation);
}

StepOutcome DockingTask::Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                              Eigen::Ref<Eigen::VectorXd> observation,
                              Eigen::Ref<Eigen::VectorXd> info) {
  SLOSHDOCK_ASSERT(action.size() == action_space_.dim(), "docking action size");
  SLOSHDOCK_ASSERT(observation.size() == observation_space_.dim(), "docking observation size");
  SLOSHDOCK_ASSERT(info.size() == static_cast<Eigen::Index>(info_names_.size()), "docking info size");
  SLOSHDOCK_ASSERT(episode_running_, "docking Step() before Reset() or after the episode ended");
  DockingEpisode& episode = *episode_;
  const double dt = episode.model().spec.integrator.control_step;
  const double n = episode.model().orbit.mean_motion;
  const Eigen::Quaterniond q_dock = dynamics::DockingAttitude();

  // Action -> wrench (the control penalty is on the whole applied wrench, normalised).
  const DockingCommand command = maps_->Command(action, episode);

  // Reference over the step (the plan valid now, at the step's two ends).
  const mpc::MpcDockingController* guidance = maps_->guidance();
  const KinematicSample agent_before = AgentKinematics(episode.state(), q_dock, n);
  mpc::Vector6 s_hat_before = mpc::Vector6::Zero(), s_hat_after = mpc::Vector6::Zero(), unused;
  mpc::AttitudeReferenceSample attitude_before, attitude_after;
  if (guidance != nullptr) {
    const double t = episode.state().time;
    guidance->planner().Reference(t, &s_hat_before, &unused);
    guidance->planner().Reference(t + dt, &s_hat_after, &unused);
    maps_->attitude_reference().Evaluate(t, &attitude_before);
    maps_->attitude_reference().Evaluate(t + dt, &attitude_after);
  }

  // Physics and the judgement (the errors and time before the step for the shaping).
  const dynamics::DockingErrors errors_before = episode.monitor().last_errors();
  const double time_before = episode.metrics().elapsed_time;
  const bool violated_before = episode.metrics().violated;
  const dynamics::DockingOutcome outcome = episode.Step(command.wrench);
  ++elapsed_steps_;
  const dynamics::DockingEpisodeMetrics& metrics = episode.metrics();
  const dynamics::DockingErrors& errors = episode.monitor().last_errors();
  const dynamics::TankerStepOutput& step_output = episode.last_step_output();

  // Reward (eq. 15, and eq. 16 for the MPC kinds) on the new state.
  DockingRewardInputs inputs;
  inputs.action = command.normalised;
  inputs.impulse = step_output.pwm.impulse;
  inputs.position_error = errors.position;
  inputs.attitude_error = errors.attitude;
  inputs.time_in_episode = metrics.elapsed_time;
  inputs.episode_duration = time_limit_;
  inputs.previous_position_error = errors_before.position;
  inputs.previous_attitude_error = errors_before.attitude;
  inputs.previous_time_in_episode = time_before;
  inputs.lateral_offset = errors.lateral_misalignment;
  inputs.previous_lateral_offset = errors_before.lateral_misalignment;
  inputs.slosh_force = step_output.slosh_mean.force_body;
  inputs.slosh_torque = step_output.slosh_mean.torque_body;
  if (guidance != nullptr) {
    inputs.tracking = true;
    inputs.agent = MeanRates(agent_before, AgentKinematics(episode.state(), q_dock, n), dt);
    inputs.reference = MeanRates(ReferenceKinematics(s_hat_before, attitude_before),
                                 ReferenceKinematics(s_hat_after, attitude_after), dt);
  }
  // The failure penalty is charged once, at the step that made the episode a failure: the
  // first constraint violation (a speed-limit breach lets the episode go on, but it can no
  // longer succeed), else the failed end.
  if (outcome == dynamics::DockingOutcome::kDocked) {
    inputs.end = DockingStepEnd::kDocked;
    if (metrics.docked_precisely) {
      inputs.precision_score = ContactPrecisionScore(scenario_.precision, metrics.final_errors);
    }
  } else if (!violated_before && (dynamics::IsTerminal(outcome) || metrics.violated)) {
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
  if (result.terminated || result.truncated) episode_running_ = false;
  maps_->Advance(command, episode);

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
  info[i++] = step_output.pwm.impulse;
  info[i++] = metrics.control_effort;
  info[i++] = step_output.slosh_mean.force_body.norm();
  info[i++] = episode.monitor().last_violation().Max();
  info[i++] = fill_;
  info[i++] = maps_->planner_iterations();
  maps_->WriteObservation(episode, observation);
  return result;
}

int DockingTask::guide_action_offset() const {
  return spec_.kind == DockingTaskKind::kMpcGuided ? observation_space_.dim() - 6 : -1;
}

}  // namespace sloshdock::tasks
