#include "sloshdock/dynamics/thrusters/thruster_layout.h"

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/thrusters/thruster_spec_fields.h"
#include "sloshdock/math/rotation.h"

namespace sloshdock::dynamics {

namespace {

// A spec reaching a layout builder must have been validated by the caller (a bug otherwise).
void AssertValidSpec(const ThrusterSpec& spec) {
  SLOSHDOCK_ASSERT(std::isfinite(spec.max_thrust) && spec.max_thrust > 0.0,
                   "ThrusterSpec not validated: max_thrust must be > 0");
  SLOSHDOCK_ASSERT(std::isfinite(spec.arm) && spec.arm > 0.0,
                   "ThrusterSpec not validated: arm must be > 0");
  SLOSHDOCK_ASSERT(std::isfinite(spec.min_on_time) && spec.min_on_time >= 0.0,
                   "ThrusterSpec not validated: min_on_time must be >= 0");
}

// Pairs every thruster with the one whose influence column is its negative; both layouts are
// built so that such a partner always exists (same position, opposite direction).
template <int kDim, int kThrusters>
void FindOppositePairs(ThrusterLayout<kDim, kThrusters>* layout) {
  const double scale = layout->influence.cwiseAbs().maxCoeff();
  for (int i = 0; i < kThrusters; ++i) {
    layout->opposite[i] = -1;
    for (int j = 0; j < kThrusters; ++j) {
      const double mismatch =
          (layout->influence.col(i) + layout->influence.col(j)).cwiseAbs().maxCoeff();
      if (j != i && mismatch <= 1e-12 * scale) {
        layout->opposite[i] = j;
        break;
      }
    }
    SLOSHDOCK_ASSERT(layout->opposite[i] >= 0, "thruster without an opposite thruster");
  }
}

}  // namespace

void ValidateThrusterSpec(const ThrusterSpec& spec, const std::string& prefix) {
  // min_on_time is compared with the control step where that is known (AllocatePwm asserts it).
  ValidateSpecFields(spec, [](auto& f, ThrusterSpec& s) { VisitThrusterFields(f, s); }, prefix);
}

MinImpulsePolicy ParseMinImpulsePolicy(const std::string& field, const std::string& text) {
  if (text == "round") return MinImpulsePolicy::kRound;
  if (text == "exact") return MinImpulsePolicy::kExact;
  throw InputError("field '" + field + "' = '" + text + "' is not allowed: allowed round, exact");
}

const char* ToString(MinImpulsePolicy policy) {
  switch (policy) {
    case MinImpulsePolicy::kRound: return "round";
    case MinImpulsePolicy::kExact: return "exact";
  }
  return "?";
}

TankerThrusterLayout MakeTankerThrusterLayout(const ThrusterSpec& spec) {
  AssertValidSpec(spec);
  TankerThrusterLayout layout;
  layout.spec = spec;
  const double thrust = spec.max_thrust;  // [N]
  const double arm = spec.arm;            // [m]

  // Thruster 4 a + 2 s + o fires along +-e_a (s = 1 for -) from +-arm (o = 1 for -) on the
  // next axis: x-firing offset along y, y-firing along z, z-firing along x.
  for (int axis = 0; axis < 3; ++axis) {
    const int offset_axis = (axis + 1) % 3;
    for (int sign_index = 0; sign_index < 2; ++sign_index) {
      for (int offset_index = 0; offset_index < 2; ++offset_index) {
        const int i = 4 * axis + 2 * sign_index + offset_index;
        Eigen::Vector3d position_body = Eigen::Vector3d::Zero();
        position_body(offset_axis) = offset_index == 0 ? arm : -arm;
        Eigen::Vector3d direction_body = Eigen::Vector3d::Zero();
        direction_body(axis) = sign_index == 0 ? 1.0 : -1.0;
        layout.position.col(i) = position_body;
        layout.direction.col(i) = direction_body;
      }
    }
  }

  // Column i = [F e_i; p_i x F e_i] [N; N m] about the dry CoM.
  for (int i = 0; i < TankerThrusterLayout::kCount; ++i) {
    const Eigen::Vector3d force_body = thrust * layout.direction.col(i);
    layout.influence.col(i).head<3>() = force_body;
    layout.influence.col(i).tail<3>() = math::Skew(layout.position.col(i)) * force_body;
  }

  // Each axis pair (force, torque) is a diamond with corners 2 F and 2 arm F.
  layout.wrench_limit << 2.0 * thrust, 2.0 * thrust, 2.0 * thrust, 2.0 * arm * thrust,
      2.0 * arm * thrust, 2.0 * arm * thrust;
  FindOppositePairs(&layout);
  return layout;
}

PlanarThrusterLayout MakePlanarThrusterLayout(const ThrusterSpec& spec) {
  AssertValidSpec(spec);
  PlanarThrusterLayout layout;
  layout.spec = spec;
  const double thrust = spec.max_thrust;  // [N]
  const double arm = spec.arm;            // [m], half the side of the square

  // Corner k at 45 + 90 k deg; thruster 2 k fires counter-clockwise, 2 k + 1 clockwise.
  const double corner_x[4] = {1.0, -1.0, -1.0, 1.0};
  const double corner_y[4] = {1.0, 1.0, -1.0, -1.0};
  for (int corner = 0; corner < 4; ++corner) {
    const Eigen::Vector3d position_body(arm * corner_x[corner], arm * corner_y[corner], 0.0);
    const Eigen::Vector3d tangent_body =
        Eigen::Vector3d(-position_body.y(), position_body.x(), 0.0) / position_body.norm();
    layout.position.col(2 * corner) = position_body;
    layout.position.col(2 * corner + 1) = position_body;
    layout.direction.col(2 * corner) = tangent_body;
    layout.direction.col(2 * corner + 1) = -tangent_body;
  }

  // Column i = [Fx; Fy; (p x f)_z] [N; N; N m].
  for (int i = 0; i < PlanarThrusterLayout::kCount; ++i) {
    const Eigen::Vector3d force_body = thrust * layout.direction.col(i);
    const Eigen::Vector3d position_body = layout.position.col(i);
    layout.influence(0, i) = force_body.x();
    layout.influence(1, i) = force_body.y();
    layout.influence(2, i) = position_body.cross(force_body).z();
  }

  // Along x (or y) all four corners can push with 1/sqrt(2) of their thrust; the torque
  // limit is all four counter-clockwise thrusters at lever arm sqrt(2) arm.
  const double sqrt2 = std::sqrt(2.0);
  layout.wrench_limit << 2.0 * sqrt2 * thrust, 2.0 * sqrt2 * thrust, 4.0 * sqrt2 * arm * thrust;
  FindOppositePairs(&layout);
  return layout;
}

}  // namespace sloshdock::dynamics
