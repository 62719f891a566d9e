// The C++ core `_sloshdock` of the Python module `sloshdock` (python/sloshdock/__init__.py is the
// public face): the tasks of the task registry as single environments, the C++ vector
// environment, exported policies, the MPC-only docking controller on a docking environment, and
// the `dock` and `eval` jobs of the evaluation library, the same code the CLI calls.
//
// Errors: bad input (InputError) becomes sloshdock.InputError, a ValueError carrying the CLI's
// one-line message. Calls that could otherwise reach an assertion (a wrong action shape, a step
// outside an episode) are checked here first, so no input aborts the interpreter. The GIL is
// released while C++ steps, plans or flies episodes.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/error.h"
#include "sloshdock/common/file_io.h"
#include "sloshdock/dynamics/docking/docking_monitor.h"
#include "sloshdock/dynamics/tanker/tanker_step.h"
#include "sloshdock/eval/data_paths.h"
#include "sloshdock/eval/docking_job.h"
#include "sloshdock/eval/docking_episode_csv.h"
#include "sloshdock/eval/docking_method.h"
#include "sloshdock/eval/docking_setup.h"
#include "sloshdock/eval/evaluation.h"
#include "sloshdock/eval/shipped_models.h"
#include "sloshdock/eval/simulation.h"
#include "sloshdock/mpc/docking/mpc_docking_controller.h"
#if defined(SLOSHDOCK_HAVE_RL)
#include "sloshdock/rl/algorithms/policy.h"
#endif
#include "sloshdock/tasks/docking_task.h"
#include "sloshdock/tasks/task.h"
#include "sloshdock/tasks/task_registry.h"
#include "sloshdock/tasks/vector_env.h"

namespace py = pybind11;

namespace sloshdock::python {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A numpy copy of a vector.
py::array_t<double> ToArray(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

// A numpy copy of a row-major matrix.
py::array_t<double> ToMatrixArray(const tasks::RowMatrix& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  std::copy(m.data(), m.data() + m.size(), out.mutable_data());
  return out;
}

// "(3,)" or "(2, 4)": a shape as Python prints it.
std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(a.shape(i));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

// Merges the map `overrides` into the map `base`, key by key (nested maps recursively).
void MergeYaml(YAML::Node base, const YAML::Node& overrides) {
  for (const auto& entry : overrides) {
    const std::string key = entry.first.as<std::string>();
    if (entry.second.IsMap() && base[key] && base[key].IsMap()) {
      MergeYaml(base[key], entry.second);
    } else {
      base[key] = entry.second;
    }
  }
}

// The task `name` from the task file `config_path` ("" = the defaults) with the sections of
// `overrides_yaml` (a YAML map, the Python keyword arguments as JSON; "" = none) merged in.
// Unknown tasks, unknown keys and values out of range throw InputError naming them.
std::unique_ptr<tasks::Task> MakeConfiguredTask(const std::string& name, const std::string& config_path,
                                                const std::string& overrides_yaml) {
  if (overrides_yaml.empty()) return tasks::MakeTaskFromFile(name, config_path);
  YAML::Node root = YAML::Node(YAML::NodeType::Map);
  if (!config_path.empty()) {
    const std::string text = ReadTextFile(config_path, "task config");
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw InputError(config_path + ": not valid YAML: " + e.what());
    }
    if (!root.IsMap()) throw InputError(config_path + ": the top level must be a map of keys");
  }
  MergeYaml(root, YAML::Load(overrides_yaml));
  YAML::Emitter emitter;
  emitter << root;
  const std::string origin = config_path.empty() ? "make() keyword arguments"
                                                 : config_path + " with make() keyword arguments";
  const ConfigNode config = ConfigNode::Parse(emitter.c_str(), origin);
  return tasks::MakeTask(name, &config);
}

// One task as an environment: reset and step with numpy arrays, the end of an episode tracked
// so that a step outside an episode is an error rather than an assertion.
class Env {
 public:
  explicit Env(std::unique_ptr<tasks::Task> task) : task_(std::move(task)) {
    observation_.setZero(task_->observation_space().dim());
    action_.setZero(task_->action_space().dim());
    info_.setZero(static_cast<Eigen::Index>(task_->info_names().size()));
    const auto& names = task_->info_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == "outcome") outcome_index_ = static_cast<int>(i);
    }
  }

  tasks::Task& task() { return *task_; }
  const tasks::Task& task() const { return *task_; }
  // Counts the episodes started, so that a controller bound to this env sees a new one.
  std::int64_t episode() const { return episode_; }
  bool running() const { return running_; }

  py::array_t<double> Reset(std::optional<std::uint64_t> seed) {
    {
      py::gil_scoped_release release;
      task_->Reset(seed, observation_);
    }
    running_ = true;
    ++episode_;
    return ToArray(observation_);
  }

  // (observation, reward, terminated, truncated, info values, outcome name).
  py::tuple Step(const DoubleArray& action) {
    if (!running_) {
      throw InputError(std::string("step() of task '") + task_->name() + "' " +
                       (episode_ == 0 ? "before reset()" : "after the episode ended: call reset()"));
    }
    const int dim = task_->action_space().dim();
    if (action.ndim() != 1 || action.shape(0) != dim) {
      throw InputError("action of task '" + task_->name() + "' has shape " + ShapeText(action) +
                       ": expected (" + std::to_string(dim) + ",)");
    }
    std::copy(action.data(), action.data() + dim, action_.data());
    tasks::StepOutcome outcome;
    {
      py::gil_scoped_release release;
      outcome = task_->Step(action_, observation_, info_);
    }
    if (outcome.terminated || outcome.truncated) running_ = false;
    return py::make_tuple(ToArray(observation_), outcome.reward, outcome.terminated, outcome.truncated,
                          ToArray(info_), OutcomeName(outcome));
  }

  py::bytes SaveState() const {
    // The running flag travels with the task's own state (one byte in front).
    return py::bytes(std::string(1, running_ ? '\1' : '\0') + task_->SaveState());
  }
  void LoadState(const std::string& state) {
    if (state.empty() || (state[0] != '\0' && state[0] != '\1')) {
      throw InputError("set_state(): not a state of get_state() (task '" + task_->name() + "')");
    }
    task_->LoadState(state.substr(1));
    running_ = state[0] == '\1';
    ++episode_;  // a bound controller re-plans from the loaded state
  }

 private:
  // A docking task's outcome ("docked", "keep_out", ...), else what the flags say.
  std::string OutcomeName(const tasks::StepOutcome& outcome) const {
    if (outcome_index_ >= 0) {
      return dynamics::ToString(static_cast<dynamics::DockingOutcome>(static_cast<int>(info_[outcome_index_])));
    }
    return outcome.terminated ? "terminated" : outcome.truncated ? "truncated" : "running";
  }

  std::unique_ptr<tasks::Task> task_;
  Eigen::VectorXd observation_, action_, info_;
  int outcome_index_ = -1;
  bool running_ = false;
  std::int64_t episode_ = 0;
};

// The C++ vector environment (tasks/vector_env.h): N copies stepped on worker threads with
// same-step autoreset. Made anew by every seeded reset.
class VectorEnvCore {
 public:
  VectorEnvCore(std::unique_ptr<tasks::Task> prototype, int num_envs, int threads)
      : prototype_(std::move(prototype)), num_envs_(num_envs), threads_(threads) {
    if (num_envs < 1) throw InputError("VectorEnv: num_envs = " + std::to_string(num_envs) + " must be >= 1");
    if (threads < 1) throw InputError("VectorEnv: threads = " + std::to_string(threads) + " must be >= 1");
  }

  py::array_t<double> Reset(std::optional<std::uint64_t> seed) {
    {
      py::gil_scoped_release release;
      if (seed.has_value() || !env_) {
        env_ = std::make_unique<tasks::VectorEnv>(*prototype_, num_envs_, threads_, seed.value_or(0));
      }
      env_->Reset();
    }
    return ToMatrixArray(env_->observations());
  }

  // (observations, rewards, terminated, truncated, infos, final observations or None).
  py::tuple Step(const DoubleArray& actions) {
    if (!env_) throw InputError("VectorEnv.step() before reset()");
    const int dim = prototype_->action_space().dim();
    if (actions.ndim() != 2 || actions.shape(0) != num_envs_ || actions.shape(1) != dim) {
      throw InputError("actions of VectorEnv('" + prototype_->name() + "') have shape " + ShapeText(actions) +
                       ": expected (" + std::to_string(num_envs_) + ", " + std::to_string(dim) + ")");
    }
    actions_.resize(num_envs_, dim);
    std::copy(actions.data(), actions.data() + actions_.size(), actions_.data());
    {
      py::gil_scoped_release release;
      env_->Step(actions_);
    }
    py::array_t<bool> terminated(num_envs_), truncated(num_envs_);
    bool any_end = false;
    for (int i = 0; i < num_envs_; ++i) {
      terminated.mutable_data()[i] = env_->terminated()[i] != 0;
      truncated.mutable_data()[i] = env_->truncated()[i] != 0;
      any_end = any_end || env_->terminated()[i] || env_->truncated()[i];
    }
    return py::make_tuple(ToMatrixArray(env_->observations()), ToArray(env_->rewards()), terminated, truncated,
                          ToMatrixArray(env_->infos()),
                          any_end ? py::object(ToMatrixArray(env_->final_observations())) : py::object(py::none()));
  }

  const tasks::Task& prototype() const { return *prototype_; }
  int num_envs() const { return num_envs_; }

 private:
  std::unique_ptr<tasks::Task> prototype_;
  int num_envs_ = 1;
  int threads_ = 1;
  std::unique_ptr<tasks::VectorEnv> env_;
  tasks::RowMatrix actions_;
};

#if defined(SLOSHDOCK_HAVE_RL)
// An exported policy (policy.pt): deterministic actions for one observation or a batch.
class PolicyCore {
 public:
  explicit PolicyCore(const std::string& path) : policy_(rl::Policy::Load(path)) {}

  py::array_t<double> Act(const DoubleArray& observations) const {
    const int obs_dim = policy_.observation_dim(), act_dim = policy_.action_dim();
    const bool batch = observations.ndim() == 2;
    if ((observations.ndim() != 1 && !batch) || observations.shape(observations.ndim() - 1) != obs_dim) {
      throw InputError("observation of policy (task '" + policy_.task_name() + "') has shape " +
                       ShapeText(observations) + ": expected (" + std::to_string(obs_dim) + ",) or (N, " +
                       std::to_string(obs_dim) + ")");
    }
    const py::ssize_t rows = batch ? observations.shape(0) : 1;
    for (py::ssize_t i = 0; i < rows * obs_dim; ++i) {
      if (std::isnan(observations.data()[i])) {
        throw InputError("observation[" + std::to_string(i % obs_dim) + "] given to the policy is NaN");
      }
    }
    py::array_t<double> actions = batch ? py::array_t<double>({rows, static_cast<py::ssize_t>(act_dim)})
                                        : py::array_t<double>(act_dim);
    const double* in = observations.data();
    double* out = actions.mutable_data();
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < rows; ++i) {
        policy_.Act(Eigen::Map<const Eigen::VectorXd>(in + i * obs_dim, obs_dim),
                    Eigen::Map<Eigen::VectorXd>(out + i * act_dim, act_dim));
      }
    }
    return actions;
  }

  const rl::Policy& policy() const { return policy_; }

 private:
  rl::Policy policy_;
};
#endif  // SLOSHDOCK_HAVE_RL

// The MPC-only docking controller (mpc/docking/mpc_docking_controller.h) flying a `docking` environment
// (wrench action): it is given the episode's measured state (the truth seen through the
// environment's navigation errors, as `sloshdock dock --controller mpc` gives it) and returns the
// normalised body wrench the task's action space takes. It is rebuilt for every episode (each
// has its own vehicle model for its fill).
class MpcControllerCore {
 public:
  explicit MpcControllerCore(Env* env) : env_(env) {
    task_ = dynamic_cast<tasks::DockingTask*>(&env->task());
    if (task_ == nullptr || task_->spec().kind != tasks::DockingTaskKind::kStandalone ||
        task_->spec().action_mode != tasks::DockingActionMode::kWrench) {
      throw InputError("MpcController: the environment must be task 'docking' with task.action_mode wrench, not '" +
                       env->task().name() + "' (docking_mpc observes the MPC-only action itself: obs[" +
                       "guide_action_offset:])");
    }
  }

  py::array_t<double> Act() {
    if (!env_->running()) throw InputError("MpcController: the environment has no running episode: call reset()");
    Eigen::VectorXd action(6);
    {
      py::gil_scoped_release release;
      if (episode_ != env_->episode() || !controller_) {
        // A new episode (or a loaded state): a controller on this episode's model and scenario.
        const tasks::DockingTaskSpec& spec = task_->spec();
        controller_ = std::make_unique<mpc::MpcDockingController>(spec.mpc, spec.attitude, task_->scenario(),
                                                                  task_->model());
        controller_->Reset(task_->episode().measured());
        episode_ = env_->episode();
      }
      const dynamics::TankerWrench wrench = controller_->Act(task_->episode().measured());
      const dynamics::TankerWrench& limits = task_->model().thrusters.wrench_limit;
      action = wrench.cwiseQuotient(limits).cwiseMax(-1.0).cwiseMin(1.0);
    }
    return ToArray(action);
  }

 private:
  Env* env_;
  tasks::DockingTask* task_ = nullptr;
  std::unique_ptr<mpc::MpcDockingController> controller_;
  std::int64_t episode_ = -1;
};

// `sloshdock dock --method NAME`: the MPC-only controller (method mpc, from `config`, "" = the
// built-in configs/mpc_docking.yaml) or a shipped or given policy, flown at every fill for
// seeds seed .. seed + episodes - 1 as the same job as the CLI's (eval/docking_job.h: worker
// threads, the truth's faults of the file `faults`, the slosh table `slosh_table` for the
// vehicle, the fault detection `fdir` "on" or "off", "" = the config's). Returns episodes.csv's text for these episodes: the method column, then dock's
// columns without the timings, as `sloshdock eval` writes them.
std::string DockEpisodesCsv(const std::string& method_name, const std::string& config, const std::string& policy,
                            const std::string& task_config, const std::vector<double>& fills_given,
                            std::uint64_t seed, int episodes, const std::string& models_dir,
                            const std::string& faults, const std::string& slosh_table, const std::string& fdir,
                            int threads) {
  RequireInRange("episodes", episodes, 1, 1000000);
  RequireInRange("threads", threads, 1, 64);
  // A given policy file, else the method's shipped model (none for mpc), as `dock --method`.
  const std::string policy_path =
      !policy.empty() ? policy : eval::DockingMethodPolicyPath("method", method_name, models_dir);
  std::optional<eval::DockingMethod> method;
  if (!policy_path.empty()) {
    method.emplace(eval::DockingMethod::Policy(policy_path, task_config));
  } else {
    method.emplace(eval::DockingMethod::Mpc(eval::LoadDockingSetup(config, std::nullopt),
                                            config.empty() ? eval::kBuiltInMpcDockingName : config, false));
  }
  if (!slosh_table.empty()) method->SetSloshTable(eval::ResolveSloshTableOption("slosh_table", slosh_table));
  if (!faults.empty()) method->SetFaults(eval::LoadFaultsOption("faults", faults));
  eval::ApplyFdirOption("fdir", fdir, &*method);
  std::vector<double> fills = fills_given;
  if (fills.empty()) fills.push_back(method->default_fill());
  for (double fill : fills) RequireInOpenRange("fill", fill, 0.0, 1.0);
  eval::DockingJobOptions job;
  job.label = "dock";
  job.fills = fills;
  job.episodes_per_fill = episodes;
  job.seed = seed;
  job.threads = threads;
  job.quiet = true;
  const eval::DockingJobResult flown = eval::FlyDockingJob(*method, job);
  const std::string label = policy.empty() ? method_name : policy;
  std::string csv = "method," + eval::DockingEpisodeCsvHeader(false);
  for (const eval::DockingEpisodeRecord& record : flown.records) {
    csv += label + ",";
    eval::AppendDockingEpisodeCsvRow(record, &csv, false);
  }
  return csv;
}

}  // namespace

}  // namespace sloshdock::python

PYBIND11_MODULE(_sloshdock, m) {
  using namespace sloshdock;
  using namespace sloshdock::python;
  m.doc() = "C++ core of the sloshdock Python module (use the package `sloshdock`, not this)";

  // Bad input: a ValueError subclass with the CLI's one-line message.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.attr("source_dir") = SLOSHDOCK_SOURCE_DIR;
  m.def("task_names", &tasks::TaskNames, "The task names make() accepts.");
  m.def("derive_seed", &tasks::DeriveSeed, py::arg("seed"), py::arg("index"),
        "The seed of copy `index` of a vector env reset with `seed` (SplitMix64).");

  py::class_<Env>(m, "Env")
      .def(py::init([](const std::string& name, const std::string& config, const std::string& overrides) {
             return std::make_unique<Env>(MakeConfiguredTask(name, config, overrides));
           }),
           py::arg("name"), py::arg("config") = "", py::arg("overrides") = "")
      .def_property_readonly("name", [](const Env& e) { return e.task().name(); })
      .def_property_readonly("observation_low", [](const Env& e) { return ToArray(e.task().observation_space().low); })
      .def_property_readonly("observation_high", [](const Env& e) { return ToArray(e.task().observation_space().high); })
      .def_property_readonly("action_low", [](const Env& e) { return ToArray(e.task().action_space().low); })
      .def_property_readonly("action_high", [](const Env& e) { return ToArray(e.task().action_space().high); })
      .def_property_readonly("info_names", [](const Env& e) { return e.task().info_names(); })
      .def_property_readonly("max_episode_steps", [](const Env& e) { return e.task().max_episode_steps(); })
      .def_property_readonly("guide_action_offset", [](const Env& e) { return e.task().guide_action_offset(); })
      .def_property_readonly("config_yaml", [](const Env& e) { return e.task().ConfigYaml(); })
      .def("reset", &Env::Reset, py::arg("seed") = py::none())
      .def("step", &Env::Step, py::arg("action"))
      .def("save_state", &Env::SaveState)
      .def("load_state", &Env::LoadState, py::arg("state"));

  py::class_<VectorEnvCore>(m, "VectorEnv")
      .def(py::init([](const std::string& name, int num_envs, int threads, const std::string& config,
                       const std::string& overrides) {
             return std::make_unique<VectorEnvCore>(MakeConfiguredTask(name, config, overrides), num_envs, threads);
           }),
           py::arg("name"), py::arg("num_envs"), py::arg("threads"), py::arg("config") = "",
           py::arg("overrides") = "")
      .def_property_readonly("num_envs", &VectorEnvCore::num_envs)
      .def_property_readonly("info_names", [](const VectorEnvCore& v) { return v.prototype().info_names(); })
      .def_property_readonly("observation_low", [](const VectorEnvCore& v) { return ToArray(v.prototype().observation_space().low); })
      .def_property_readonly("observation_high", [](const VectorEnvCore& v) { return ToArray(v.prototype().observation_space().high); })
      .def_property_readonly("action_low", [](const VectorEnvCore& v) { return ToArray(v.prototype().action_space().low); })
      .def_property_readonly("action_high", [](const VectorEnvCore& v) { return ToArray(v.prototype().action_space().high); })
      .def("reset", &VectorEnvCore::Reset, py::arg("seed") = py::none())
      .def("step", &VectorEnvCore::Step, py::arg("actions"));

  // Exported policies need the RL layer (builds with SLOSHDOCK_WITH_TORCH=ON).
#if defined(SLOSHDOCK_HAVE_RL)
  py::class_<PolicyCore>(m, "Policy")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("algorithm", [](const PolicyCore& p) { return p.policy().algorithm(); })
      .def_property_readonly("task_name", [](const PolicyCore& p) { return p.policy().task_name(); })
      .def_property_readonly("observation_dim", [](const PolicyCore& p) { return p.policy().observation_dim(); })
      .def_property_readonly("action_dim", [](const PolicyCore& p) { return p.policy().action_dim(); })
      .def("act", &PolicyCore::Act, py::arg("observations"));
#endif

  py::class_<MpcControllerCore>(m, "MpcController")
      .def(py::init<Env*>(), py::arg("env"), py::keep_alive<1, 2>())
      .def("act", &MpcControllerCore::Act);

  m.def(
      "dock_csv",
      [](const std::string& method, const std::string& config, const std::string& policy,
         const std::string& task_config, const std::vector<double>& fills, std::uint64_t seed, int episodes,
         const std::string& models_dir, const std::string& faults, const std::string& slosh_table,
         const std::string& fdir, int threads) {
        py::gil_scoped_release release;
        return DockEpisodesCsv(method, config, policy, task_config, fills, seed, episodes, models_dir, faults,
                               slosh_table, fdir, threads);
      },
      py::arg("method"), py::arg("config"), py::arg("policy"), py::arg("task_config"), py::arg("fills"),
      py::arg("seed"), py::arg("episodes"), py::arg("models_dir"), py::arg("faults"), py::arg("slosh_table"),
      py::arg("fdir"), py::arg("threads"));

  m.def(
      "simulate",
      [](const std::string& config_path) {
        eval::SimulationOutput output;
        {
          py::gil_scoped_release release;
          const ConfigNode root = ConfigNode::LoadFile(config_path);
          output = eval::RunSimulation(config_path, root);
        }
        return py::make_tuple(output.history_csv, output.summary.dump(), output.failure);
      },
      py::arg("config"));

  m.def(
      "run_evaluation",
      [](const std::string& task, const std::string& methods, int runs, const std::string& fills,
         std::uint64_t seed, int threads, const std::string& models_dir, const std::string& out_dir,
         const std::string& slosh_table, const std::string& faults, const std::string& fdir) {
        eval::EvalOptions options;
        options.task = task;
        options.methods = methods;
        options.runs = runs;
        options.fills = fills;
        options.seed = seed;
        options.threads = threads;
        options.models_dir = models_dir;
        options.out_dir = out_dir;
        options.quiet = true;
        options.slosh_table = slosh_table;
        options.faults = faults;
        options.fdir = fdir;
        py::gil_scoped_release release;
        return eval::RunEvaluation(options);
      },
      py::arg("task"), py::arg("methods"), py::arg("runs"), py::arg("fills"), py::arg("seed"), py::arg("threads"),
      py::arg("models_dir"), py::arg("out_dir"), py::arg("slosh_table"), py::arg("faults"), py::arg("fdir"));
}
