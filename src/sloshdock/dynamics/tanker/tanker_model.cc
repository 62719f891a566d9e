#include "sloshdock/dynamics/tanker/tanker_model.h"

#include <Eigen/LU>
#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/portable_math.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/tanker/tanker_spec_fields.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {

ActuationKind ParseActuationKind(const std::string& field, const std::string& text) {
  if (text == "thrusters") return ActuationKind::kThrusters;
  if (text == "ideal") return ActuationKind::kIdeal;
  throw InputError("field '" + field + "' = '" + text + "' is not allowed: allowed thrusters, ideal");
}

const char* ToString(ActuationKind kind) {
  return kind == ActuationKind::kThrusters ? "thrusters" : "ideal";
}

namespace {

void ValidateBody(const TankerBodySpec& body) {
  ValidateSpecFields(body, [](auto& f, TankerBodySpec& s) { VisitTankerBodyFields(f, s); }, "tanker");
  // Principal moments of a real body satisfy the triangle inequality I_i <= I_j + I_k.
  for (int i = 0; i < 3; ++i) {
    const double others = body.dry_inertia((i + 1) % 3) + body.dry_inertia((i + 2) % 3);
    if (body.dry_inertia(i) > others * (1.0 + 1e-12)) {
      ThrowOutOfRange("tanker.dry_inertia[" + std::to_string(i) + "]", body.dry_inertia(i),
                      "<= the sum of the other two principal moments (" +
                          FormatNumber(others) + ")");
    }
  }
  if (body.tank_offset.norm() > 100.0) {
    ThrowOutOfRange("tanker.tank_offset (norm)", body.tank_offset.norm(), "[0, 100] m");
  }
}

void ValidateIntegrator(const IntegratorSpec& integrator) {
  ValidateSpecFields(integrator, [](auto& f, IntegratorSpec& s) { VisitIntegratorFields(f, s); },
                     "simulation");
}

// Mass and inertia about the dry CoM of a point mass m at p [m, body].
Eigen::Matrix3d PointMassInertia(double m, const Eigen::Vector3d& p) {
  return m * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
}

// The hub's first moment, inertia and mass matrix about the dry CoM: the dry body, m0 at the
// tank centre and m1 at `slosh_mass_position` (total_mass already set).
void SetHubMassProperties(const Eigen::Vector3d& slosh_mass_position, TankerModel* model) {
  const Eigen::Vector3d& b = model->tank_offset;
  model->hub_first_moment = model->slosh.fixed_mass * b + model->slosh.slosh_mass * slosh_mass_position;
  model->hub_inertia = model->dry_inertia + PointMassInertia(model->slosh.fixed_mass, b) +
                       PointMassInertia(model->slosh.slosh_mass, slosh_mass_position);
  // Hub mass matrix for the unknowns [a_body; alpha_body] about the dry CoM.
  Eigen::Matrix<double, 6, 6> hub_mass_matrix;
  hub_mass_matrix.block<3, 3>(0, 0) = model->total_mass * Eigen::Matrix3d::Identity();
  hub_mass_matrix.block<3, 3>(0, 3) = -math::Skew(model->hub_first_moment);
  hub_mass_matrix.block<3, 3>(3, 0) = math::Skew(model->hub_first_moment);
  hub_mass_matrix.block<3, 3>(3, 3) = model->hub_inertia;
  model->hub_mass_matrix_inverse = hub_mass_matrix.inverse();
}

}  // namespace

TankerModel BuildTankerModel(const TankerSpec& spec) {
  ValidateBody(spec.body);
  ValidateIntegrator(spec.integrator);
  ValidateThrusterSpec(spec.thrusters, "thrusters");
  if (spec.thrusters.min_on_time > spec.integrator.control_step) {
    ThrowOutOfRange("thrusters.min_on_time", spec.thrusters.min_on_time,
                    "[0, simulation.control_step = " + FormatNumber(spec.integrator.control_step) +
                        "]");
  }

  TankerModel model;
  model.spec = spec;
  model.orbit = BuildOrbitModel(spec.orbit, "orbit");
  model.thrusters = MakeTankerThrusterLayout(spec.thrusters);

  // Liquid parameters; the automatic damping reference is the single-axis full-thrust acceleration.
  const double liquid_mass_estimate = spec.slosh.liquid_density * spec.slosh.fill * 4.0 / 3.0 *
                                      M_PI * portable::Pow(spec.slosh.radius, 3);
  const double full_thrust_acceleration =
      model.thrusters.wrench_limit(0) / (spec.body.dry_mass + liquid_mass_estimate);
  model.slosh = BuildSloshParams(spec.slosh, full_thrust_acceleration, "tank");

  model.dry_mass = spec.body.dry_mass;
  model.dry_inertia = spec.body.dry_inertia.asDiagonal();
  model.tank_offset = spec.body.tank_offset;
  model.total_mass = model.dry_mass + model.slosh.liquid_mass;
  model.pendulum_free = spec.slosh.model == SloshModelKind::kCoupled;

  // Hub point masses: m0 at the tank centre, and m1 at the hinge (free pendulum) or at its
  // locked position (frozen); a rigid liquid has m1 = 0 and everything in m0.
  const Eigen::Vector3d& b = model.tank_offset;
  const Eigen::Vector3d slosh_mass_position =
      spec.slosh.model == SloshModelKind::kFrozen
          ? Eigen::Vector3d(b + model.slosh.pendulum_length * model.slosh.frozen_direction)
          : b;
  SetHubMassProperties(slosh_mass_position, &model);
  return model;
}

TankerModel OutsideSloshHubModel(const TankerModel& model, double rigid_liquid_mass) {
  RequireInRange("rigid_liquid_mass (the slosh-load provider's)", rigid_liquid_mass, 0.0,
                 model.slosh.liquid_mass);
  TankerModel hub = model;
  hub.slosh.fixed_mass = rigid_liquid_mass;
  hub.slosh.slosh_mass = 0.0;
  hub.pendulum_free = false;
  hub.total_mass = hub.dry_mass + rigid_liquid_mass;
  SetHubMassProperties(hub.tank_offset, &hub);
  return hub;
}

}  // namespace sloshdock::dynamics
