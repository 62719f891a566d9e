// The 6-DOF docking tanker: a dry hub with a partially filled spherical tank and 12 on/off
// thrusters, in the target's RSW frame (docs/physics.md sections 1-4).
//
// TankerSpec is user-editable (YAML: configs/docking_fill*.yaml); BuildTankerModel validates it
// once into an immutable TankerModel; the time-varying TankerState is separate (docs/design.md rule 1).
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "sloshdock/dynamics/orbit/orbit.h"
#include "sloshdock/dynamics/slosh/slosh_params.h"
#include "sloshdock/dynamics/thrusters/thruster_layout.h"

namespace sloshdock::dynamics {

// Mass properties and geometry of the dry spacecraft, body axes, origin at the dry CoM.
struct TankerBodySpec {
  double dry_mass = 250.0;                                        // M [kg]
  Eigen::Vector3d dry_inertia = Eigen::Vector3d(100.0, 100.0, 150.0);  // principal moments [kg m^2]
  Eigen::Vector3d tank_offset = Eigen::Vector3d(-0.3, 0.0, 0.0);  // tank centre b [m, body]
  Eigen::Vector3d docking_port = Eigen::Vector3d(1.0, 0.0, 0.0);  // chaser port [m, body]
};

// How the commanded wrench reaches the hub.
enum class ActuationKind {
  kThrusters,  // PWM on/off thrusters with minimum impulse bit (the real vehicle)
  kIdeal,      // the commanded wrench, constant over the step, unlimited (tests, ablations)
};

struct IntegratorSpec {
  double control_step = 1.0;  // one control step, the PWM period [s]
  double max_substep = 0.1;   // longest RK4 substep [s]
};

struct TankerSpec {
  OrbitSpec orbit;
  TankerBodySpec body;
  SloshSpec slosh;
  ThrusterSpec thrusters;
  IntegratorSpec integrator;
  ActuationKind actuation = ActuationKind::kThrusters;
};

ActuationKind ParseActuationKind(const std::string& field, const std::string& text);
const char* ToString(ActuationKind kind);

// A thruster stuck on over [start, end) [s] (tanker_faults.h).
struct ThrusterStuckOn {
  int thruster = 0;    // index in the layout (thruster_layout.h), 0-11
  double start = 0.0;  // [s]
  double end = 0.0;    // [s], > start
};

// The thruster faults of a truth model (tanker_faults.h, BuildTruthTankerModel). Inactive (the
// default): the thrusters are the nominal ones. Active: StepTanker allocates the on-times with
// the nominal layout (what the controller knows), zeroes those of failed thrusters, lengthens
// those of stuck ones, and fires them through `truth`.
struct ThrusterFaultModel {
  bool active = false;
  TankerThrusterLayout truth;         // scaled and tilted influence columns
  std::array<double, 12> thrust{};    // each thruster's true thrust [N]
  std::array<double, 12> failed_from{};  // fails off from this time [s] (+inf = never)
  std::vector<ThrusterStuckOn> stuck_on;
};

// Validated, immutable tanker model with the mass properties the equations of motion need.
struct TankerModel {
  TankerSpec spec;
  OrbitModel orbit;
  SloshParams slosh;
  TankerThrusterLayout thrusters;

  double dry_mass = 0.0;                               // M [kg]
  Eigen::Matrix3d dry_inertia = Eigen::Matrix3d::Zero();  // about the dry CoM [kg m^2, body]
  Eigen::Vector3d tank_offset = Eigen::Vector3d::Zero();  // hinge / tank centre b [m, body]
  double total_mass = 0.0;                             // M + m_L [kg]
  // The hub: dry body plus every liquid mass that moves rigidly with it, with the free
  // pendulum's mass counted at its hinge (its offset L1 u enters through the coupling terms).
  Eigen::Vector3d hub_first_moment = Eigen::Vector3d::Zero();  // sum m_k p_k [kg m, body]
  Eigen::Matrix3d hub_inertia = Eigen::Matrix3d::Zero();       // about the dry CoM [kg m^2]
  // Inverse of the hub's 6x6 mass matrix [[m I, -[h]x], [[h]x, I_hub]] (constant).
  Eigen::Matrix<double, 6, 6> hub_mass_matrix_inverse = Eigen::Matrix<double, 6, 6>::Zero();
  bool pendulum_free = false;  // kCoupled: the pendulum has its own two degrees of freedom
  ThrusterFaultModel thruster_faults;  // truth models only (tanker_faults.h)
};

// Validates the spec and derives the model. Throws InputError naming the field on bad input.
TankerModel BuildTankerModel(const TankerSpec& spec);

// The hub of `model` for an outside slosh-load provider (slosh/slosh_load_provider.h): the dry
// body with `rigid_liquid_mass` [kg, in [0, m_L]] rigidly at the tank centre and no pendulum;
// the rest of the liquid is the provider's. Throws InputError for a mass out of range.
TankerModel OutsideSloshHubModel(const TankerModel& model, double rigid_liquid_mass);

}  // namespace sloshdock::dynamics
