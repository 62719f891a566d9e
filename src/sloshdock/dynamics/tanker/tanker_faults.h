// Faults and dispersions of the docking tanker: how the truth differs from the model
// that every controller keeps. The `faults` section of a docking config, task config or
// `--faults FILE`; off by default (every value neutral), and applied to the truth only:
//
//   navigation  what the controller and the policy observe is the true relative position,
//               velocity, attitude and rate plus white noise and a constant bias per episode,
//               both drawn from the episode's seed (NavigationErrors). The judge (contact, zone,
//               keep-out) and the reward always use the truth.
//   thrusters   per-thruster thrust scale, a misalignment angle per thruster, thrusters failed
//               off from a time, thrusters stuck on for a time window. The controller allocates
//               its on-times with the nominal layout; the truth fires them through the faulty
//               one (TankerModel::thruster_faults, applied in StepTanker).
//   mass        the truth's dry mass, inertia and tank offset differ from the model's by
//               fractions.
//   slosh       a damping-ratio scale and another equivalent-pendulum table for the truth.
//   orbit_model the truth's relative orbit (two_body: nonlinear relative motion).
//
// YAML (every key optional):
//   faults:
//     navigation: {position_noise: 0.01, velocity_noise: 0.0005, attitude_noise_deg: 0.05,
//                  rate_noise_deg_s: 0.002, position_bias: 0.01, velocity_bias: 0.0002,
//                  attitude_bias_deg: 0.05, rate_bias_deg_s: 0.001}   # 1-sigma
//     (the names without a unit, attitude_noise, rate_noise, attitude_bias and rate_bias, are
//     still read, in the same units, with a deprecation notice)
//     thrusters:
//       thrust_scale: 0.8            # one number for every thruster, or a list of 12
//       misalignment_deg: 0          # one number or 12 [deg]
//       failed_off: [{thruster: 0, from: 0}]                # from [s], any number of them
//       stuck_on: [{thruster: 3, start: 100, end: 110}]     # [s], any number of them
//     a failure time may be a range, drawn per episode: from: [200, 600]; a stuck-on window
//     without an end and a duration is stuck for good; its start may be a range too, then with
//     a duration: {thruster: 3, start: [200, 600], duration: 60}
//     mass: {dry_mass: 0.1, inertia: 0.1, tank_offset: 0}   # truth = model x (1 + fraction)
//     slosh: {damping_scale: 1, table: builtin:sp106}       # table "" = the model's
//     orbit_model: two_body                                 # "" = the model's
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sloshdock/common/config_node.h"
#include "sloshdock/common/rng.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/tanker/tanker_model.h"
#include "sloshdock/dynamics/tanker/tanker_state.h"

namespace sloshdock::dynamics {

// 1-sigma navigation errors. Noise is drawn afresh every control step; the bias once per
// episode. Attitude errors are a small rotation about a random body axis (each component of the
// rotation vector drawn with this sigma), rates in body axes.
struct NavigationErrorSpec {
  double position_noise = 0.0;   // [m, RSW, per axis]
  double velocity_noise = 0.0;   // [m/s, RSW, per axis]
  double attitude_noise_deg = 0.0;  // [deg, body, per axis]
  double rate_noise_deg_s = 0.0;    // [deg/s, body, per axis]
  double position_bias = 0.0;       // [m]
  double velocity_bias = 0.0;       // [m/s]
  double attitude_bias_deg = 0.0;   // [deg]
  double rate_bias_deg_s = 0.0;     // [deg/s]
};

struct ThrusterFailure {
  int thruster = 0;         // index in the layout (thruster_layout.h), 0-11
  NumberOrRange from = 0.0;  // fails off at this time [s] (a range: drawn per episode); fires nothing afterwards
};

// A thruster stuck on from `start` [s] (a range: drawn per episode) until `end` [s], or for
// `duration` [s] from the start; with neither, stuck for good.
struct ThrusterStuckOnFault {
  static constexpr double kForGood = std::numeric_limits<double>::infinity();
  int thruster = 0;
  NumberOrRange start = 0.0;
  double end = kForGood;       // > every start
  double duration = kForGood;  // > 0; not with an end
};

struct ThrusterFaultSpec {
  std::array<double, 12> thrust_scale = Ones();       // truth thrust / nominal [-], in [0, 2]
  std::array<double, 12> misalignment_deg = Zeros();  // firing direction tilt [deg], in [0, 30]
  std::vector<ThrusterFailure> failed_off;
  std::vector<ThrusterStuckOnFault> stuck_on;

  static std::array<double, 12> Ones() { std::array<double, 12> a; a.fill(1.0); return a; }
  static std::array<double, 12> Zeros() { std::array<double, 12> a; a.fill(0.0); return a; }
};

// Truth = model x (1 + fraction).
struct MassPropertyErrorSpec {
  double dry_mass = 0.0;     // [-], in (-0.5, 1]
  double inertia = 0.0;      // every principal moment [-], in (-0.5, 1]
  double tank_offset = 0.0;  // the tank centre's offset from the dry CoM [-], in [-1, 1]
};

struct SloshTruthSpec {
  double damping_scale = 1.0;  // multiplies the truth's damping ratio [-], in [0.05, 20]
  std::string table;           // the truth's table (a file or builtin:...); "" = the model's
};

struct FaultsSpec {
  // The truth's relative-orbit model: "" = the model's, else cw, two_body or inertial (the
  // MPC keeps planning on its linearised CW model).
  std::string orbit_model;
  NavigationErrorSpec navigation;
  ThrusterFaultSpec thrusters;
  MassPropertyErrorSpec mass;
  SloshTruthSpec slosh;
};

// True when any fault is set (else the truth is the model and nothing is drawn).
bool AnyFault(const FaultsSpec& faults);
bool AnyNavigationError(const NavigationErrorSpec& navigation);
bool AnyTruthFault(const FaultsSpec& faults);  // anything but navigation
bool AnyThrusterFault(const ThrusterFaultSpec& thrusters);
// True when some failure or stuck-on start is a range (drawn per episode).
bool AnyDrawnThrusterFault(const ThrusterFaultSpec& thrusters);

// Throws InputError naming the field ("faults.thrusters.thrust_scale[3]") and its range.
void ValidateFaultsSpec(const FaultsSpec& faults);
// Reads the `faults` section of `root` when present (a relative slosh.table from
// `config_folder`), then validates.
void ReadFaultsSpec(const ConfigNode& root, FaultsSpec* faults, const std::string& config_folder = "");
// Every field, as the `faults:` section.
std::string FaultsSpecToYaml(const FaultsSpec& faults);
// Loads the `faults` section of the file `path` (and nothing else: another key is refused).
FaultsSpec LoadFaultsFile(const std::string& path);
// The same from a parsed faults file (a relative slosh.table from `config_folder`).
FaultsSpec FaultsFromConfig(const ConfigNode& root, const std::string& config_folder);

// The truth's vehicle: `nominal` with the mass and slosh faults applied (the thruster faults
// live in the model, see BuildTruthTankerModel).
TankerSpec TruthTankerSpec(const TankerSpec& nominal, const FaultsSpec& faults);
// The truth model: BuildTankerModel(TruthTankerSpec) with the thruster faults compiled in (a
// ranged time at its low end; DrawThrusterFaultTimes draws an episode's).
TankerModel BuildTruthTankerModel(const TankerSpec& nominal, const FaultsSpec& faults);
// One episode's failure and stuck-on times in `faults` (a truth model's): the fixed ones as
// given, each range drawn uniformly, in the spec's order, from a generator of its own derived
// from `episode_seed` (the episode's other draws stay as they are).
void DrawThrusterFaultTimes(const ThrusterFaultSpec& spec, std::uint64_t episode_seed, ThrusterFaultModel* faults);

// What the controller observes: the truth plus the navigation errors of one episode.
class NavigationErrors {
 public:
  NavigationErrors() = default;
  // Draws the episode's bias from a generator of its own, derived from `episode_seed`, so that
  // the episode's other draws (its start) are unchanged.
  NavigationErrors(const NavigationErrorSpec& spec, std::uint64_t episode_seed);
  bool active() const { return active_; }
  // The measured state: `truth` with r_rsw, v_rsw, q_rsw_body and w_body perturbed (the
  // pendulum's state and the time as they are). Draws this step's noise.
  TankerState Measure(const TankerState& truth);
  // The spec, generator and bias, for a mid-episode save (Task::SaveState); LoadState restores
  // all of them (into any NavigationErrors) or throws InputError for a foreign string.
  std::string SaveState() const;
  void LoadState(const std::string& text);

 private:
  NavigationErrorSpec spec_;
  bool active_ = false;
  Rng rng_{0};
  Eigen::Vector3d position_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude_bias_ = Eigen::Vector3d::Zero();  // [rad]
  Eigen::Vector3d rate_bias_ = Eigen::Vector3d::Zero();      // [rad/s]
};

}  // namespace sloshdock::dynamics
