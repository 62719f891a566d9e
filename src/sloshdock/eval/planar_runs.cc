#if defined(SLOSHDOCK_HAVE_RL)

#include "sloshdock/eval/planar_runs.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "sloshdock/eval/csv_row.h"
#include "sloshdock/eval/policy_pool.h"
#include "sloshdock/eval/policy_task_config.h"
#include "sloshdock/eval/record_fields.h"
#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/rl/algorithms/policy.h"
#include "sloshdock/tasks/planar_lab_task.h"

namespace sloshdock::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegree = M_PI / 180.0;

// JSON has no NaN: missing values become null.
nlohmann::json Number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

}  // namespace

struct PlanarMethod::Impl {
  std::string policy_path;  // "" = the MPC alone
  std::string algorithm = "mpc";
  std::string task_config;
  bool with_mpc = true;
  tasks::PlanarLabTaskSpec spec;
  std::unique_ptr<tasks::PlanarLabTask> prototype;
  std::unique_ptr<PolicyPool> policies = std::make_unique<PolicyPool>();  // empty: the MPC
};

PlanarMethod::PlanarMethod(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PlanarMethod::PlanarMethod(PlanarMethod&&) noexcept = default;
PlanarMethod& PlanarMethod::operator=(PlanarMethod&&) noexcept = default;
PlanarMethod::~PlanarMethod() = default;

namespace {

// The task in test mode with the settings of `task_config` ("" = the defaults).
void BuildTask(bool with_mpc, const std::string& task_config,
               tasks::PlanarLabTaskSpec* spec, std::unique_ptr<tasks::PlanarLabTask>* prototype) {
  *spec = tasks::DefaultPlanarLabTaskSpec(with_mpc);
  if (!task_config.empty()) {
    const ConfigNode root = ConfigNode::LoadFile(task_config);
    tasks::ReadPlanarLabTaskSpec(root, with_mpc, spec);
    root.RequireAllKeysUsed();
  }
  spec->mode = tasks::PlanarLabMode::kTest;  // always the test protocol
  *prototype = std::make_unique<tasks::PlanarLabTask>(*spec, with_mpc);
}

}  // namespace

PlanarMethod PlanarMethod::Mpc(const std::string& task_config_path) {
  auto impl = std::make_unique<Impl>();
  impl->task_config = task_config_path;
  BuildTask(true, task_config_path, &impl->spec, &impl->prototype);
  return PlanarMethod(std::move(impl));
}

PlanarMethod PlanarMethod::Policy(const std::string& policy_path, const std::string& task_config_path) {
  const rl::Policy policy = rl::Policy::Load(policy_path);
  const std::string task = policy.task_name();
  if (task != "planar_lab" && task != "planar_lab_mpc") {
    throw InputError("policy '" + policy_path + "' was trained on task '" + task +
                     "'; the planar lab flies policies of planar_lab or planar_lab_mpc");
  }
  auto impl = std::make_unique<Impl>();
  impl->policy_path = policy_path;
  impl->policies = std::make_unique<PolicyPool>(policy_path);
  impl->algorithm = policy.algorithm();
  impl->with_mpc = task == "planar_lab_mpc";
  impl->task_config = PolicyTaskConfigPath(task_config_path, policy_path);
  BuildTask(impl->with_mpc, impl->task_config, &impl->spec, &impl->prototype);
  const tasks::PlanarLabTask& prototype = *impl->prototype;
  if (policy.observation_dim() != prototype.observation_space().dim() ||
      policy.action_dim() != prototype.action_space().dim()) {
    throw InputError(fmt::format("policy '{}' has observation/action sizes {}/{}, task '{}' has {}/{}",
                                 policy_path, policy.observation_dim(), policy.action_dim(), task,
                                 prototype.observation_space().dim(), prototype.action_space().dim()));
  }
  return PlanarMethod(std::move(impl));
}

bool PlanarMethod::is_policy() const { return !impl_->policy_path.empty(); }
std::string PlanarMethod::task_name() const { return impl_->with_mpc ? "planar_lab_mpc" : "planar_lab"; }
std::string PlanarMethod::algorithm() const { return impl_->algorithm; }
std::string PlanarMethod::task_config() const { return impl_->task_config; }
std::string PlanarMethod::source() const { return is_policy() ? impl_->policy_path : "planar MPC"; }
int PlanarMethod::pushes() const { return impl_->spec.pushes.count; }
std::string PlanarMethod::ResolvedConfigYaml() const {
  return tasks::PlanarLabTaskSpecToYaml(impl_->spec, impl_->with_mpc);
}

PlanarEpisodeRecord PlanarMethod::Fly(std::uint64_t seed, std::string* history) const {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<rl::Policy> policy = impl_->policies->Borrow();
  tasks::PlanarLabTask task = *impl_->prototype;
  Eigen::VectorXd observation(task.observation_space().dim());
  Eigen::VectorXd info(task.info_names().size());
  Eigen::VectorXd action(3);
  const int i_stable = task.InfoIndex("stable"), i_push = task.InfoIndex("push");
  const int i_time = task.InfoIndex("time"), i_success = task.InfoIndex("success");
  const int i_position = task.InfoIndex("position_error");
  const int i_rotation = task.InfoIndex("rotation_error_deg");
  const int i_impulse = task.InfoIndex("impulse");
  const double control_step = task.platform().control_step();
  if (history != nullptr) {
    *history = "time,x,y,theta_deg,vx,vy,omega_deg_s,position_error,rotation_error_deg,push";
    for (int k = 1; k <= task.platform_state().previous_on_time.size(); ++k) {
      *history += ",thruster_" + std::to_string(k);
    }
    *history += "\n";
  }

  PlanarEpisodeRecord r;
  r.seed = seed;
  r.first_stable_time = kNaN;
  task.Reset(seed, observation);
  int open_push = -1;  // index of the last push not yet re-stabilised from
  for (;;) {
    if (policy == nullptr) {
      task.MpcAction(action);
    } else {
      policy->Act(observation, action);
    }
    const tasks::StepOutcome outcome = task.Step(action, observation, info);
    ++r.steps;
    r.episode_return += outcome.reward;
    r.impulse += info[i_impulse];
    r.mean_position_error += info[i_position];
    r.mean_rotation_error_deg += info[i_rotation];
    const double t = info[i_time];
    if (history != nullptr) {
      const dynamics::PlanarPlatformState& s = task.platform_state();
      CsvRow row(history);
      row.Add(t).Add(s.x(0)).Add(s.x(1)).Add(s.x(2) / kDegree).Add(s.x(3)).Add(s.x(4));
      row.Add(s.x(5) / kDegree).Add(info[i_position]).Add(info[i_rotation]).Add(info[i_push] == 1.0);
      for (int k = 0; k < s.previous_on_time.size(); ++k) row.Add(s.previous_on_time(k) / control_step);
    }
    if (info[i_push] == 1.0) {
      r.push_time.push_back(t);
      r.restabilise_time.push_back(kNaN);
      open_push = static_cast<int>(r.push_time.size()) - 1;
    }
    if (info[i_stable] == 1.0) {
      if (!std::isfinite(r.first_stable_time)) r.first_stable_time = t;
      if (open_push >= 0) {
        r.restabilise_time[open_push] = t - r.push_time[open_push];
        open_push = -1;
      }
    }
    if (outcome.terminated || outcome.truncated) {
      r.terminated = outcome.terminated;
      r.success = info[i_success] == 1.0;
      break;
    }
  }
  // Pushes that never came (a terminated episode) count as not re-stabilised.
  const std::size_t pushes = task.push_steps().size();
  while (r.push_time.size() < pushes) {
    r.push_time.push_back(kNaN);
    r.restabilise_time.push_back(kNaN);
  }
  r.mean_position_error /= r.steps;
  r.mean_rotation_error_deg /= r.steps;
  impl_->policies->Return(std::move(policy));
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string PlanarEpisodeCsvHeader(int pushes, bool timings) {
  std::string csv = "seed,stable_after_every_push,terminated";
  for (int p = 1; p <= pushes; ++p) csv += fmt::format(",push{}_time_s,push{}_restabilise_s", p, p);
  csv += ",first_stable_s,mean_position_error_m,mean_rotation_error_deg,impulse_N_s,return,steps";
  csv += timings ? ",wall_time_s\n" : "\n";
  return csv;
}

void AppendPlanarEpisodeCsvRow(const PlanarEpisodeRecord& r, int pushes, std::string* csv, bool timings) {
  CsvRow row(csv);
  row.Add(static_cast<unsigned long long>(r.seed)).Add(r.success).Add(r.terminated);
  for (int p = 0; p < pushes; ++p) row.AddOptional(r.push_time[p]).AddOptional(r.restabilise_time[p]);
  row.AddOptional(r.first_stable_time).Add(r.mean_position_error).Add(r.mean_rotation_error_deg);
  row.Add(r.impulse).Add(r.episode_return).Add(r.steps);
  if (timings) row.Add(r.wall_time_s);
}

std::string SerializePlanarEpisodeRecord(const PlanarEpisodeRecord& r) {
  std::string line = fmt::format("{} {} {} {}", r.seed, r.success ? 1 : 0, r.terminated ? 1 : 0, r.push_time.size());
  for (std::size_t p = 0; p < r.push_time.size(); ++p) {
    line += fmt::format(" {:a} {:a}", r.push_time[p], r.restabilise_time[p]);
  }
  line += fmt::format(" {:a} {:a} {:a} {:a} {:a} {} {:a}", r.first_stable_time, r.mean_position_error,
                      r.mean_rotation_error_deg, r.impulse, r.episode_return, r.steps, r.wall_time_s);
  return line;
}

bool ParsePlanarEpisodeRecord(const std::string& line, PlanarEpisodeRecord* record) {
  RecordFields fields(line);
  PlanarEpisodeRecord r;
  r.seed = static_cast<std::uint64_t>(fields.Seed());
  r.success = fields.Integer() != 0;
  r.terminated = fields.Integer() != 0;
  const long long pushes = fields.Integer();
  fields.Require(pushes <= 1000 && fields.size() == static_cast<std::size_t>(11 + 2 * pushes));
  if (!fields.ok()) return false;
  // NaN stands for a missing time (a push that never came or never re-stabilised).
  for (long long p = 0; p < pushes; ++p) {
    r.push_time.push_back(fields.Real(true));
    r.restabilise_time.push_back(fields.Real(true));
  }
  r.first_stable_time = fields.Real(true);
  r.mean_position_error = fields.Real();
  r.mean_rotation_error_deg = fields.Real();
  r.impulse = fields.Real();
  r.episode_return = fields.Real();
  r.steps = static_cast<int>(fields.Integer());
  r.wall_time_s = fields.Real();
  if (!fields.ok()) return false;
  *record = r;
  return true;
}

nlohmann::json PlanarAggregate::ToJson(bool timings) const {
  nlohmann::json json;
  json["episodes"] = episodes;
  json["stable_after_every_push"] = {{"episodes", successes},
                                     {"fraction", success_ratio()},
                                     {"fraction_95ci", {success_low, success_high}}};
  json["restabilise_time_s"] = nlohmann::json::array();
  for (std::size_t p = 0; p < restabilise.size(); ++p) {
    json["restabilise_time_s"].push_back({{"push", p + 1},
                                          {"recovered", restabilise[p].count},
                                          {"mean", Number(restabilise[p].mean)},
                                          {"std", Number(restabilise[p].stddev)}});
  }
  json["mean_position_error_m"] = {Number(position_error.mean), Number(position_error.stddev)};
  json["mean_rotation_error_deg"] = {Number(rotation_error.mean), Number(rotation_error.stddev)};
  json["impulse_N_s"] = {Number(impulse.mean), Number(impulse.stddev)};
  if (timings) json["wall_time_per_episode_s"] = {Number(wall_time.mean), Number(wall_time.stddev)};
  return json;
}

PlanarAggregate AggregatePlanar(const std::vector<const PlanarEpisodeRecord*>& records, int pushes) {
  PlanarAggregate a;
  std::vector<double> position, rotation, impulse, wall;
  std::vector<std::vector<double>> restabilise(pushes);
  for (const PlanarEpisodeRecord* r : records) {
    ++a.episodes;
    a.successes += r->success ? 1 : 0;
    a.steps += r->steps;
    position.push_back(r->mean_position_error);
    rotation.push_back(r->mean_rotation_error_deg);
    impulse.push_back(r->impulse);
    wall.push_back(r->wall_time_s);
    for (int p = 0; p < pushes && p < static_cast<int>(r->restabilise_time.size()); ++p) {
      if (std::isfinite(r->restabilise_time[p])) restabilise[p].push_back(r->restabilise_time[p]);
    }
  }
  if (a.episodes > 0) std::tie(a.success_low, a.success_high) = WilsonInterval(a.successes, a.episodes);
  for (const std::vector<double>& times : restabilise) a.restabilise.push_back(ComputeMeanStd(times));
  a.position_error = ComputeMeanStd(position);
  a.rotation_error = ComputeMeanStd(rotation);
  a.impulse = ComputeMeanStd(impulse);
  a.wall_time = ComputeMeanStd(wall);
  return a;
}

}  // namespace sloshdock::eval

#endif  // SLOSHDOCK_HAVE_RL
