#include "sloshdock/eval/docking_method.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sloshdock/eval/csv_row.h"
#include "sloshdock/eval/policy_pool.h"
#include "sloshdock/eval/policy_task_config.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"
#include "sloshdock/tasks/docking_episode.h"
#include "sloshdock/tasks/docking_task_spec.h"
#if defined(SLOSHDOCK_HAVE_RL)
#include "sloshdock/eval/policy_controller.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/tasks/docking_task.h"
#endif

namespace sloshdock::eval {

namespace {

constexpr double kDegree = M_PI / 180.0;

// Writes the per-step history of one episode, with the MPC reference next to the state and
// each thruster's on-time as a fraction of the control step.
class HistoryWriter : public tasks::DockingEpisodeObserver {
 public:
  // `guidance` gives the reference columns (zero without one: a standalone policy).
  HistoryWriter(const mpc::MpcDockingController* guidance, double control_step)
      : guidance_(guidance), control_step_(control_step) {
    csv_ = "time,x_rsw,y_rsw,z_rsw,vx_rsw,vy_rsw,vz_rsw,ref_x,ref_y,ref_z,ref_vx,ref_vy,ref_vz,"
           "qx,qy,qz,q4,wx_body,wy_body,wz_body,pendulum_deflection_deg,fs_x,fs_y,fs_z,taus_x,"
           "taus_y,taus_z,real_fx,real_fy,real_fz,real_mx,real_my,real_mz,impulse,"
           "position_error,speed,attitude_error_deg,rate_deg_s,port_s_gap,lateral_misalignment,"
           "closing_speed,lateral_speed,violation";
    for (int k = 1; k <= 12; ++k) csv_ += ",thruster_" + std::to_string(k);
    // The slosh pendulum's direction (unit, body), for `sloshdock cfd replay`'s initial liquid.
    csv_ += ",pendulum_ux,pendulum_uy,pendulum_uz\n";
  }
  void OnStep(const tasks::DockingEpisode& episode) override {
    const dynamics::TankerState& s = episode.state();
    const dynamics::TankerStepOutput& out = episode.last_step_output();
    const dynamics::DockingErrors& e = episode.monitor().last_errors();
    mpc::Vector6 ref = mpc::Vector6::Zero(), ref_dot;
    if (guidance_ != nullptr) guidance_->planner().Reference(s.time, &ref, &ref_dot);
    CsvRow row(&csv_);
    row.Add(s.time).AddAll(s.r_rsw).AddAll(s.v_rsw).AddAll(ref).AddAll(s.q_rsw_body.coeffs());
    row.AddAll(s.w_body);
    row.Add(portable::Acos(std::clamp(-s.pendulum_direction_body.x(), -1.0, 1.0)) / kDegree);
    row.AddAll(out.slosh_mean.force_body).AddAll(out.slosh_mean.torque_body);
    row.AddAll(out.pwm.realised).Add(out.pwm.impulse);
    row.Add(e.position).Add(e.speed).Add(e.attitude / kDegree).Add(e.rate / kDegree);
    row.Add(e.port_s_gap).Add(e.lateral_misalignment).Add(e.closing_speed).Add(e.lateral_speed);
    row.Add(episode.monitor().last_violation().Max());
    for (int k = 0; k < 12; ++k) row.Add(out.pwm.on_time(k) / control_step_);
    row.AddAll(s.pendulum_direction_body);
  }
  const std::string& csv() const { return csv_; }

 private:
  const mpc::MpcDockingController* guidance_;
  double control_step_;
  std::string csv_;
};

}  // namespace

struct DockingMethod::Impl {
  bool policy = false;
  // MPC-only.
  DockingSetup setup;
  std::string config_name;
  bool initial_state_from_config = false;
  // Policy.
  std::string policy_path;
#if defined(SLOSHDOCK_HAVE_RL)
  tasks::DockingTaskSpec task;
  std::unique_ptr<PolicyPool> policies;  // copies of the policy for the episodes in flight
#endif

  // The method's nominal vehicle and the truth's faults: the policy's task's, else the setup's.
  dynamics::TankerSpec& vehicle() {
#if defined(SLOSHDOCK_HAVE_RL)
    if (policy) return task.tanker;
#endif
    return setup.tanker;
  }
  dynamics::FaultsSpec& faults() {
#if defined(SLOSHDOCK_HAVE_RL)
    if (policy) return task.faults;
#endif
    return setup.faults;
  }
  fdir::ThrusterFdirSpec& fdir() {
#if defined(SLOSHDOCK_HAVE_RL)
    if (policy) return task.fdir;
#endif
    return setup.fdir;
  }
};

DockingMethod::DockingMethod(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DockingMethod::DockingMethod(DockingMethod&&) noexcept = default;
DockingMethod& DockingMethod::operator=(DockingMethod&&) noexcept = default;
DockingMethod::~DockingMethod() = default;

DockingMethod DockingMethod::Mpc(const DockingSetup& setup, const std::string& config_name,
                                 bool initial_state_from_config) {
  if (initial_state_from_config && !setup.has_initial_state) {
    throw InputError("option '--initial-state-from-config' needs an initial_state section in " +
                     config_name);
  }
  auto impl = std::make_unique<Impl>();
  impl->setup = setup;
  impl->config_name = config_name;
  impl->initial_state_from_config = initial_state_from_config;
  return DockingMethod(std::move(impl));
}

DockingMethod DockingMethod::Policy(const std::string& policy_path,
                                    const std::string& task_config_path) {
#if defined(SLOSHDOCK_HAVE_RL)
  const rl::Policy policy = rl::Policy::Load(policy_path);
  const std::string task = policy.task_name();
  const tasks::DockingTaskKind* kind = nullptr;
  static constexpr tasks::DockingTaskKind kKinds[] = {tasks::DockingTaskKind::kStandalone,
                                                      tasks::DockingTaskKind::kMpcGuided,
                                                      tasks::DockingTaskKind::kResidual};
  for (const tasks::DockingTaskKind& k : kKinds) {
    if (task == tasks::TaskName(k)) kind = &k;
  }
  if (kind == nullptr) {
    throw InputError("policy '" + policy_path + "' was trained on task '" + task +
                     "'; docking flies policies of docking, docking_mpc or docking_residual");
  }
  tasks::DockingTaskSpec spec = tasks::DefaultDockingTaskSpec(*kind);
  const std::string config = PolicyTaskConfigPath(task_config_path, policy_path);
  if (!config.empty()) {
    // A policy keeps the planner it was trained with: a task config written before
    // mpc.input_cost existed meant the quadratic planner by its missing keys.
    mpc::PinPreFuelGuidanceDefaults(&spec.mpc);
    // And the slosh model: one written before the CFD-calibrated pendulum became the default
    // meant the SP-106 pendulum by its missing tank.slosh_table.
    spec.tanker.slosh.table_path.clear();
    // And the reward and action: one written before the shaped reward and the velocity action
    // existed meant eq. 15's literal per-step bonuses and the wrench action.
    tasks::PinPreShapingTaskDefaults(&spec);
    const ConfigNode root = ConfigNode::LoadFile(config);
    tasks::ReadDockingTaskSpec(root, &spec, std::filesystem::path(config).parent_path().string());
    root.RequireAllKeysUsed();
  }
  spec.mode = tasks::TaskMode::kTest;
  tasks::DockingTask probe(spec);
  if (probe.observation_space().dim() != policy.observation_dim() ||
      probe.action_space().dim() != policy.action_dim()) {
    throw InputError("policy '" + policy_path + "' expects " +
                     std::to_string(policy.observation_dim()) + " observations, task '" + task +
                     "' with these settings gives " + std::to_string(probe.observation_space().dim()) +
                     " (pass the training run's task config with --task-config)");
  }
  auto impl = std::make_unique<Impl>();
  impl->policy = true;
  impl->policy_path = policy_path;
  impl->policies = std::make_unique<PolicyPool>(policy_path);
  impl->task = spec;
  return DockingMethod(std::move(impl));
#else
  (void)task_config_path;
  throw InputError("policy '" + policy_path + "' cannot be flown: this build has no RL "
                   "(build with SLOSHDOCK_WITH_TORCH=ON)");
#endif
}

bool DockingMethod::is_policy() const { return impl_->policy; }

double DockingMethod::default_fill() const {
#if defined(SLOSHDOCK_HAVE_RL)
  if (impl_->policy) return impl_->task.fill != 0.0 ? impl_->task.fill : impl_->task.tanker.slosh.fill;
#endif
  return impl_->setup.tanker.slosh.fill;
}

bool DockingMethod::thread_safe() const {
  return impl_->policy || impl_->setup.mpc.backend != mpc::QpBackend::kIpopt;
}

std::string DockingMethod::ResolvedConfigYaml(double fill) const {
#if defined(SLOSHDOCK_HAVE_RL)
  if (impl_->policy) {
    tasks::DockingTaskSpec task = impl_->task;
    if (fill > 0.0) task.fill = task.tanker.slosh.fill = fill;
    return tasks::DockingTaskSpecToYaml(task);
  }
#endif
  DockingSetup setup = impl_->setup;
  if (fill > 0.0) setup.tanker.slosh.fill = fill;
  return DockingSetupToYaml(setup);
}

std::string DockingMethod::source() const {
  return impl_->policy ? impl_->policy_path : impl_->config_name;
}

std::string DockingMethod::slosh_table() const { return impl_->vehicle().slosh.table_path; }

std::string DockingMethod::slosh_table_text() const {
  const dynamics::SloshSpec& slosh = impl_->vehicle().slosh;
  if (const dynamics::SpherePendulumTable* loaded = dynamics::LoadedSloshTable(slosh)) return loaded->source_text();
  return dynamics::SpherePendulumTable::SourceText(slosh.table_path);
}

void DockingMethod::SetSloshTable(const SloshTableOption& table) {
  dynamics::SloshSpec& slosh = impl_->vehicle().slosh;
  slosh.table_path = table.path;
  slosh.table = table.table;
}

void DockingMethod::SetFaults(const dynamics::FaultsSpec& faults) {
  dynamics::ValidateFaultsSpec(faults);
  impl_->faults() = faults;
}

const dynamics::FaultsSpec& DockingMethod::faults() const { return impl_->faults(); }

void DockingMethod::SetFdirEnabled(bool enabled) { impl_->fdir().enabled = enabled; }

bool DockingMethod::fdir_enabled() const { return impl_->fdir().enabled; }

void ApplyFdirOption(const std::string& option, const std::string& value, DockingMethod* method) {
  if (value.empty()) return;
  if (value != "on" && value != "off") {
    throw InputError("option '" + option + "' = '" + value + "' is not allowed: allowed on or off");
  }
  method->SetFdirEnabled(value == "on");
}

dynamics::FaultsSpec LoadFaultsOption(const std::string& option, const std::string& path) {
  try {
    return dynamics::LoadFaultsFile(path);
  } catch (const InputError& e) {
    throw InputError("option '" + option + "' = '" + path + "': " + e.what());
  }
}

SloshTableOption ResolveSloshTableOption(const std::string& option, const std::string& path) {
  SloshTableOption table;
  if (dynamics::SpherePendulumTable::Named(path, option) != nullptr) {  // builtin:sp106, builtin:cfd
    table.path = path;
    return table;
  }
  // Absolute, so that the resolved configs and the job fingerprint name one file.
  table.path = std::filesystem::absolute(path).lexically_normal().string();
  try {
    table.table = std::make_shared<const dynamics::SpherePendulumTable>(
        dynamics::SpherePendulumTable::LoadFile(table.path));
  } catch (const InputError& e) {
    throw InputError("option '" + option + "' = '" + path + "': " + e.what());
  }
  return table;
}

DockingEpisodeRecord DockingMethod::Fly(double fill, std::uint64_t seed, std::string* history) const {
  const auto wall_start = std::chrono::steady_clock::now();
  // The method's vehicle, scenario and faults: the MPC-only config's, or the policy's task in
  // test mode. The controller keeps the nominal vehicle and sees the navigated state; the truth
  // flies (and the fuel floor is of) the faulty vehicle.
  dynamics::TankerSpec vehicle;
  dynamics::DockingScenarioSpec scenario;
  dynamics::FaultsSpec faults;
  fdir::ThrusterFdirSpec fdir;
  double contact_speed = 0.0;
#if defined(SLOSHDOCK_HAVE_RL)
  tasks::DockingTaskSpec task;
  if (impl_->policy) {
    task = impl_->task;
    task.fill = fill;
    vehicle = tasks::DockingVehicle(task, fill);
    scenario = tasks::DockingTaskScenario(task);
    faults = task.faults;
    fdir = task.fdir;
    contact_speed = task.mpc.contact_speed;
  } else
#endif
  {
    vehicle = impl_->setup.tanker;
    vehicle.slosh.fill = fill;
    scenario = impl_->setup.scenario;
    faults = impl_->setup.faults;
    fdir = impl_->setup.fdir;
    contact_speed = impl_->setup.mpc.contact_speed;
  }
  tasks::DockingEpisode episode(vehicle, scenario, faults, fdir);
  // The start of docs/physics.md 5 from the episode seed (the same for every method), or the
  // config's.
  Rng rng(seed);
  episode.Reset(impl_->initial_state_from_config
                    ? impl_->setup.initial_state
                    : dynamics::SampleDockingInitialState(scenario, episode.model().orbit.mean_motion, &rng),
                seed);

  // The controller: the MPC-only controller, or the policy.
  std::unique_ptr<mpc::MpcDockingController> mpc_only;
  std::unique_ptr<tasks::DockingEpisodeController> controller;
#if defined(SLOSHDOCK_HAVE_RL)
  std::unique_ptr<rl::Policy> policy;
  if (impl_->policy) {
    policy = impl_->policies->Borrow();
    controller = std::make_unique<PolicyDockingController>(*policy, task, episode);
  } else
#endif
  {
    mpc_only = std::make_unique<mpc::MpcDockingController>(impl_->setup.mpc, impl_->setup.attitude,
                                                           scenario, episode.model());
    controller = std::make_unique<tasks::MeasuredStateController>(mpc_only.get(), mpc_only.get());
  }

  HistoryWriter writer(controller->guidance(), episode.model().spec.integrator.control_step);
  tasks::FlyDockingEpisode(&episode, controller.get(), history != nullptr ? &writer : nullptr);

  DockingEpisodeRecord record;
  record.fill = fill;
  record.result.seed = seed;
  record.result.metrics = episode.metrics();
  record.result.success = episode.outcome() == dynamics::DockingOutcome::kDocked;
  if (controller->guidance() != nullptr) record.planner = controller->guidance()->planner().stats();
  record.fuel_floor = episode.FuelFloor(contact_speed);
  record.fdir = episode.fault_report();
  record.truth_fault = episode.truth_fault();
  if (history != nullptr) *history = writer.csv();
#if defined(SLOSHDOCK_HAVE_RL)
  controller.reset();
  if (policy) impl_->policies->Return(std::move(policy));
#endif
  record.result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return record;
}

std::vector<double> ParseFillList(const std::string& option, const std::string& text,
                                  double default_fill) {
  if (text.empty()) return {default_fill};
  std::vector<double> fills;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    double fill = 0.0;
    try {
      std::size_t used = 0;
      fill = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("option '" + option + "' = '" + item +
                       "' is not a number: allowed numbers in (0, 1)");
    }
    RequireInOpenRange(option, fill, 0.0, 1.0);
    fills.push_back(fill);
  }
  if (fills.empty()) throw InputError("option '" + option + "' lists no fill: allowed numbers in (0, 1)");
  return fills;
}

}  // namespace sloshdock::eval
