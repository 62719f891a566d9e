#include "sloshdock/dynamics/tanker/tanker_faults.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/common/state_archive.h"

namespace sloshdock::dynamics {

namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr char kNavigationStateTag[] = "navigation-errors";

// The navigation fields by their YAML names, with the name each had before its unit was part of
// it ("" = never renamed).
struct NavigationField {
  const char* name;
  const char* old_name;
  double NavigationErrorSpec::*field;
};

const std::array<NavigationField, 8>& NavigationFields() {
  static const std::array<NavigationField, 8> fields = {{
      {"position_noise", "", &NavigationErrorSpec::position_noise},
      {"velocity_noise", "", &NavigationErrorSpec::velocity_noise},
      {"attitude_noise_deg", "attitude_noise", &NavigationErrorSpec::attitude_noise_deg},
      {"rate_noise_deg_s", "rate_noise", &NavigationErrorSpec::rate_noise_deg_s},
      {"position_bias", "", &NavigationErrorSpec::position_bias},
      {"velocity_bias", "", &NavigationErrorSpec::velocity_bias},
      {"attitude_bias_deg", "attitude_bias", &NavigationErrorSpec::attitude_bias_deg},
      {"rate_bias_deg_s", "rate_bias", &NavigationErrorSpec::rate_bias_deg_s},
  }};
  return fields;
}

// Upper bounds of the navigation sigmas: far beyond any sensor, still finite physics.
double NavigationLimit(const std::string& name) {
  if (name.rfind("position", 0) == 0) return 10.0;  // [m]
  if (name.rfind("velocity", 0) == 0) return 1.0;   // [m/s]
  if (name.rfind("attitude", 0) == 0) return 30.0;  // [deg]
  return 10.0;                                      // rate [deg/s]
}

// The fields of the `faults` section, in the order of FaultsSpecToYaml (a stuck thruster's end
// after its start and the orbit model's word are checked after the walk).
template <class Fields>
void VisitFaultsFields(Fields& f, FaultsSpec& s) {
  f.Section("faults", [&] {
    f.Word("orbit_model", &s.orbit_model, {"", "cw", "two_body", "inertial"});
    f.Section("navigation", [&] {
      for (const NavigationField& item : NavigationFields()) {
        const Allowed allowed = Allowed::In(0.0, NavigationLimit(item.name));
        if (*item.old_name) {
          f.Renamed(item.name, item.old_name, &(s.navigation.*item.field), allowed);
        } else {
          f.Number(item.name, &(s.navigation.*item.field), allowed);
        }
      }
    });
    f.Section("thrusters", [&] {
      ThrusterFaultSpec& t = s.thrusters;
      f.List("thrust_scale", t.thrust_scale.data(), 12, Allowed::In(0.0, 2.0), NumberStyle::kShortest, true);
      f.List("misalignment_deg", t.misalignment_deg.data(), 12, Allowed::In(0.0, 30.0), NumberStyle::kShortest,
             true);
      ThrusterFailure failure;
      failure.thruster = -1;
      f.Records("failed_off", &t.failed_off, failure, [](auto& r, ThrusterFailure& x) {
        r.Number("thruster", &x.thruster, Allowed::In(0, 11));
        r.Range("from", &x.from, Allowed::NonNegative());
      });
      ThrusterStuckOnFault stuck;
      stuck.thruster = -1;
      f.Records("stuck_on", &t.stuck_on, stuck, [](auto& r, ThrusterStuckOnFault& x) {
        r.Number("thruster", &x.thruster, Allowed::In(0, 11));
        r.Range("start", &x.start, Allowed::NonNegative());
        // The end is bounded by the start, checked after the walk.
        r.Optional("end", &x.end, ThrusterStuckOnFault::kForGood, Allowed::Finite());
        r.Optional("duration", &x.duration, ThrusterStuckOnFault::kForGood, Allowed::Positive());
      });
    });
    f.Section("mass", [&] {
      f.Number("dry_mass", &s.mass.dry_mass, Allowed::InLeftOpen(-0.5, 1.0));
      f.Number("inertia", &s.mass.inertia, Allowed::InLeftOpen(-0.5, 1.0));
      f.Number("tank_offset", &s.mass.tank_offset, Allowed::In(-1.0, 1.0));
    });
    f.Section("slosh", [&] {
      f.Number("damping_scale", &s.slosh.damping_scale, Allowed::In(0.05, 20.0));
      f.Path("table", &s.slosh.table, EmptyPath::kQuotedEmpty);
    });
  });
}

Eigen::Vector3d NormalVector(Rng* rng, double sigma) {
  if (!(sigma > 0.0)) return Eigen::Vector3d::Zero();
  // Every component drawn, in order, so that one seed gives one vector.
  const double x = rng->Normal(), y = rng->Normal(), z = rng->Normal();
  return sigma * Eigen::Vector3d(x, y, z);
}

// A small rotation by the rotation vector `theta` [rad].
Eigen::Quaterniond RotationOf(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (!(angle > 0.0)) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
}

// The tilt axis of a thruster firing along `direction`: perpendicular to it and to the body
// axis after its main axis (x -> y, y -> z, z -> x), so that every tilt is reproducible.
Eigen::Vector3d TiltAxis(const Eigen::Vector3d& direction) {
  int main_axis = 0;
  direction.cwiseAbs().maxCoeff(&main_axis);
  const Eigen::Vector3d next = Eigen::Vector3d::Unit((main_axis + 1) % 3);
  return direction.cross(next).normalized();
}

// The failure and stuck-on times of `spec` into `faults`: each range drawn from `rng`, in the
// spec's order, or at its low end without one.
void CompileThrusterFaultTimes(const ThrusterFaultSpec& spec, Rng* rng, ThrusterFaultModel* faults) {
  const auto time_of = [rng](const NumberOrRange& time) {
    return time.drawn() && rng != nullptr ? rng->Uniform(time.low, time.high) : time.low;
  };
  faults->failed_from.fill(std::numeric_limits<double>::infinity());
  for (const ThrusterFailure& failure : spec.failed_off) {
    faults->failed_from[failure.thruster] = std::min(faults->failed_from[failure.thruster], time_of(failure.from));
  }
  faults->stuck_on.clear();
  for (const ThrusterStuckOnFault& stuck : spec.stuck_on) {
    ThrusterStuckOn window;
    window.thruster = stuck.thruster;
    window.start = time_of(stuck.start);
    window.end = stuck.end != ThrusterStuckOnFault::kForGood ? stuck.end : window.start + stuck.duration;
    faults->stuck_on.push_back(window);
  }
}

}  // namespace

bool AnyNavigationError(const NavigationErrorSpec& navigation) {
  for (const NavigationField& item : NavigationFields()) {
    if (navigation.*item.field != 0.0) return true;
  }
  return false;
}

bool AnyThrusterFault(const ThrusterFaultSpec& t) {
  for (int i = 0; i < 12; ++i) {
    if (t.thrust_scale[i] != 1.0 || t.misalignment_deg[i] != 0.0) return true;
  }
  return !t.failed_off.empty() || !t.stuck_on.empty();
}

bool AnyDrawnThrusterFault(const ThrusterFaultSpec& t) {
  for (const ThrusterFailure& failure : t.failed_off) {
    if (failure.from.drawn()) return true;
  }
  for (const ThrusterStuckOnFault& stuck : t.stuck_on) {
    if (stuck.start.drawn()) return true;
  }
  return false;
}

bool AnyTruthFault(const FaultsSpec& f) {
  return AnyThrusterFault(f.thrusters) || f.mass.dry_mass != 0.0 || f.mass.inertia != 0.0 ||
         f.mass.tank_offset != 0.0 || f.slosh.damping_scale != 1.0 || !f.slosh.table.empty() ||
         !f.orbit_model.empty();
}

bool AnyFault(const FaultsSpec& faults) { return AnyNavigationError(faults.navigation) || AnyTruthFault(faults); }

void ValidateFaultsSpec(const FaultsSpec& faults) {
  ValidateSpecFields(faults, [](auto& f, FaultsSpec& s) { VisitFaultsFields(f, s); });
  for (std::size_t k = 0; k < faults.thrusters.stuck_on.size(); ++k) {
    const ThrusterStuckOnFault& stuck = faults.thrusters.stuck_on[k];
    const std::string field = "faults.thrusters.stuck_on[" + std::to_string(k) + "]";
    const bool has_end = stuck.end != ThrusterStuckOnFault::kForGood;
    if (has_end && stuck.duration != ThrusterStuckOnFault::kForGood) {
      throw InputError("field '" + field + "' has both an end and a duration: give one (neither: stuck for good)");
    }
    if (has_end && !(stuck.end > stuck.start.high)) {
      ThrowOutOfRange(field + ".end", stuck.end,
                      "> start (" + FormatNumber(stuck.start.high) + (stuck.start.drawn() ? ", its latest" : "") + ")");
    }
  }
  if (!faults.orbit_model.empty()) ParseOrbitModelKind("faults.orbit_model", faults.orbit_model);
}

void ReadFaultsSpec(const ConfigNode& root, FaultsSpec* f, const std::string& config_folder) {
  ReadSpecFields(root, f, [](auto& f, FaultsSpec& s) { VisitFaultsFields(f, s); }, config_folder);
  ValidateFaultsSpec(*f);
}

std::string FaultsSpecToYaml(const FaultsSpec& faults) {
  return SpecFieldsToYaml(faults, [](auto& f, FaultsSpec& s) { VisitFaultsFields(f, s); });
}

FaultsSpec LoadFaultsFile(const std::string& path) {
  return FaultsFromConfig(ConfigNode::LoadFile(path), std::filesystem::path(path).parent_path().string());
}

FaultsSpec FaultsFromConfig(const ConfigNode& root, const std::string& config_folder) {
  FaultsSpec faults;
  ReadFaultsSpec(root, &faults, config_folder);
  root.RequireAllKeysUsed();
  return faults;
}

TankerSpec TruthTankerSpec(const TankerSpec& nominal, const FaultsSpec& faults) {
  TankerSpec truth = nominal;
  truth.body.dry_mass *= 1.0 + faults.mass.dry_mass;
  truth.body.dry_inertia *= 1.0 + faults.mass.inertia;
  truth.body.tank_offset *= 1.0 + faults.mass.tank_offset;
  truth.slosh.damping_scale *= faults.slosh.damping_scale;
  if (!faults.slosh.table.empty()) truth.slosh.table_path = faults.slosh.table;
  if (!faults.orbit_model.empty()) truth.orbit.model = ParseOrbitModelKind("faults.orbit_model", faults.orbit_model);
  return truth;
}

TankerModel BuildTruthTankerModel(const TankerSpec& nominal, const FaultsSpec& faults) {
  TankerModel truth = BuildTankerModel(TruthTankerSpec(nominal, faults));
  const ThrusterFaultSpec& t = faults.thrusters;
  if (!AnyThrusterFault(t)) return truth;
  ThrusterFaultModel& f = truth.thruster_faults;
  f.active = true;
  f.truth = truth.thrusters;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d d = truth.thrusters.direction.col(i);
    const Eigen::Vector3d tilted =
        Eigen::AngleAxisd(t.misalignment_deg[i] * kDegree, TiltAxis(d)).toRotationMatrix() * d;
    f.thrust[i] = t.thrust_scale[i] * truth.thrusters.spec.max_thrust;
    f.truth.direction.col(i) = tilted;
    f.truth.influence.col(i).head<3>() = f.thrust[i] * tilted;
    f.truth.influence.col(i).tail<3>() = f.thrust[i] * truth.thrusters.position.col(i).cross(tilted);
  }
  CompileThrusterFaultTimes(t, nullptr, &f);
  return truth;
}

void DrawThrusterFaultTimes(const ThrusterFaultSpec& spec, std::uint64_t episode_seed, ThrusterFaultModel* faults) {
  Rng rng(episode_seed ^ 0x7468727573746572ULL);
  CompileThrusterFaultTimes(spec, &rng, faults);
}

NavigationErrors::NavigationErrors(const NavigationErrorSpec& spec, std::uint64_t episode_seed)
    : spec_(spec), active_(AnyNavigationError(spec)), rng_(episode_seed ^ 0x6e61766967617465ULL) {
  position_bias_ = NormalVector(&rng_, spec.position_bias);
  velocity_bias_ = NormalVector(&rng_, spec.velocity_bias);
  attitude_bias_ = NormalVector(&rng_, spec.attitude_bias_deg * kDegree);
  rate_bias_ = NormalVector(&rng_, spec.rate_bias_deg_s * kDegree);
}

TankerState NavigationErrors::Measure(const TankerState& truth) {
  if (!active_) return truth;
  TankerState measured = truth;
  measured.r_rsw += position_bias_ + NormalVector(&rng_, spec_.position_noise);
  measured.v_rsw += velocity_bias_ + NormalVector(&rng_, spec_.velocity_noise);
  const Eigen::Vector3d theta = attitude_bias_ + NormalVector(&rng_, spec_.attitude_noise_deg * kDegree);
  measured.q_rsw_body = (truth.q_rsw_body * RotationOf(theta)).normalized();
  measured.w_body += rate_bias_ + NormalVector(&rng_, spec_.rate_noise_deg_s * kDegree);
  return measured;
}

std::string NavigationErrors::SaveState() const {
  StateWriter out(kNavigationStateTag);
  out.Value(active_);
  for (const NavigationField& item : NavigationFields()) out.Value(spec_.*item.field);
  out.String(rng_.SaveState());
  out.Matrix(position_bias_);
  out.Matrix(velocity_bias_);
  out.Matrix(attitude_bias_);
  out.Matrix(rate_bias_);
  return out.bytes();
}

void NavigationErrors::LoadState(const std::string& text) {
  StateReader in(text, kNavigationStateTag);
  NavigationErrors loaded = *this;
  loaded.active_ = in.Value<bool>("active");
  for (const NavigationField& item : NavigationFields()) {
    loaded.spec_.*item.field = in.Value<double>(item.name);
  }
  loaded.rng_.LoadState(in.String("generator"));
  in.Matrix("position bias", &loaded.position_bias_);
  in.Matrix("velocity bias", &loaded.velocity_bias_);
  in.Matrix("attitude bias", &loaded.attitude_bias_);
  in.Matrix("rate bias", &loaded.rate_bias_);
  in.Finish();
  *this = loaded;
}

}  // namespace sloshdock::dynamics
