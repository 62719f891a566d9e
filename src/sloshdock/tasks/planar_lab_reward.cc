#include "sloshdock/tasks/planar_lab_reward.h"

#include <cmath>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/tasks/tracking_penalty.h"

namespace sloshdock::tasks {

namespace {

// Largest k0 accepted: beyond it the sigmoid is a step at the tolerance scale of 1 mm / 0.06 deg.
constexpr double kMaxSharpness = 1e3;

// Psi / (1 + exp(k e)) written so that a large k e underflows to 0 instead of overflowing.
double Sigmoid(double psi, double k, double error) {
  const double z = k * error;
  if (z > 0.0) {
    const double e = portable::Exp(-z);
    return psi * e / (1.0 + e);
  }
  return psi / (1.0 + portable::Exp(z));
}

// The fields of the `reward` section, in the order of configs/tasks/planar_lab.yaml.
template <class Fields>
void VisitPlanarRewardFields(Fields& f, PlanarRewardSpec& s) {
  f.Section("reward", [&] {
    f.Vector("control_weights", &s.control_weights, Allowed::NonNegative());
    f.Number("psi_rotation", &s.psi_rotation, Allowed::NonNegative());
    f.Number("psi_position", &s.psi_position, Allowed::NonNegative());
    f.Number("k0_rotation", &s.k0_rotation, Allowed::InOpen(0.0, kMaxSharpness));
    f.Number("k0_position", &s.k0_position, Allowed::InOpen(0.0, kMaxSharpness));
    f.Vector("tracking_weights", &s.tracking_weights, Allowed::NonNegative());
    f.List("tracking_scales", s.tracking_scales.data(), 4, Allowed::Positive());
    f.Number("failure_penalty", &s.failure_penalty, Allowed::NonNegative());
  });
}

constexpr auto kPlanarRewardFields = [](auto& f, PlanarRewardSpec& s) { VisitPlanarRewardFields(f, s); };

}  // namespace

void ValidatePlanarRewardSpec(const PlanarRewardSpec& spec) {
  ValidateSpecFields(spec, kPlanarRewardFields);
}

void ReadPlanarRewardSpec(const ConfigNode& root, PlanarRewardSpec* spec) {
  ReadSpecFields(root, spec, kPlanarRewardFields);
  ValidatePlanarRewardSpec(*spec);
}

std::string PlanarRewardSpecToYaml(const PlanarRewardSpec& spec) {
  return SpecFieldsToYaml(spec, kPlanarRewardFields);
}

double PlanarSharpness(double k0, double t, double episode_duration) {
  return k0 * (1.0 + t / episode_duration);
}

PlanarRewardTerms PlanarReward(const PlanarRewardSpec& spec, const Eigen::Vector3d& action,
                               double rotation_error, double position_error, double t,
                               double episode_duration) {
  PlanarRewardTerms terms;
  terms.control = -(spec.control_weights.cwiseProduct(action.cwiseAbs2())).sum();
  terms.rotation = Sigmoid(spec.psi_rotation,
                           PlanarSharpness(spec.k0_rotation, t, episode_duration), rotation_error);
  terms.position = Sigmoid(spec.psi_position,
                           PlanarSharpness(spec.k0_position, t, episode_duration), position_error);
  terms.total = terms.control + terms.rotation + terms.position;
  return terms;
}

double PlanarTrackingTerm(const PlanarRewardSpec& spec, const dynamics::PlanarVector& reference_rate,
                          const dynamics::PlanarVector& agent_rate) {
  const dynamics::PlanarVector e = reference_rate - agent_rate;
  const Eigen::Vector4d& scale = spec.tracking_scales;
  const double position_rate = TrackingPenalty(e(0) / scale(0)) + TrackingPenalty(e(1) / scale(0));  // (xdot, ydot)
  const double velocity_rate = TrackingPenalty(e(3) / scale(1)) + TrackingPenalty(e(4) / scale(1));  // (xddot, yddot)
  const double attitude_rates =
      TrackingPenalty(e(2) / scale(2)) + TrackingPenalty(e(5) / scale(3));  // (thetadot, thetaddot)
  return -(spec.tracking_weights(0) * position_rate + spec.tracking_weights(1) * velocity_rate +
           spec.tracking_weights(2) * attitude_rates);
}

}  // namespace sloshdock::tasks
