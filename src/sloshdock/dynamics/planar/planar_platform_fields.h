// The field list of PlanarPlatformSpec (sections platform, thrusters, lab_effects), from which
// ReadPlanarPlatformSpec, ValidatePlanarPlatformSpec and PlanarPlatformSpecToYaml derive
// (common/spec_fields.h). The thrusters section is the thruster module's field list.
#pragma once

#include <cmath>
#include <string>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/dynamics/planar/planar_platform.h"
#include "sloshdock/dynamics/thrusters/thruster_spec_fields.h"

namespace sloshdock::dynamics {

// The fields in the order of configs/planar_platform.yaml; `actuation` is not among them (the
// simulate CLI's simulation.actuation, the planar tasks' task.actuation). Ranges bounded by the
// control step follow it (it is checked first).
template <class Fields>
void VisitPlanarPlatformFields(Fields& f, PlanarPlatformSpec& s) {
  // Validation bounds beyond plain positivity, chosen wide enough for ablations.
  constexpr double kMaxControlStep = 10.0;        // [s]
  constexpr double kMaxPositionNoiseStd = 0.1;    // [m]
  constexpr double kMaxAngleNoiseStdDeg = 10.0;   // [deg]
  constexpr double kMaxMeasurementRate = 1e4;     // [Hz]
  // 25 times the lab's residual slope: beyond that the floor is tilted, not levelled.
  constexpr double kMaxSlopeAcceleration = 0.05;  // [m/s^2]

  f.Section("platform", [&] {
    f.Number("mass", &s.mass, Allowed::Positive());
    f.Number("inertia", &s.inertia, Allowed::Positive());
    f.Number("floor_length_x", &s.floor_length_x, Allowed::Positive());
    f.Number("floor_length_y", &s.floor_length_y, Allowed::Positive());
    f.Number("control_step", &s.control_step, Allowed::InLeftOpen(0.0, kMaxControlStep));
    f.Number("max_substep", &s.max_substep, Allowed::InLeftOpen(0.0, s.control_step));
    f.Number("position_tolerance", &s.stability.position_tolerance, Allowed::Positive());
    f.Number("speed_tolerance", &s.stability.speed_tolerance, Allowed::Positive());
    f.Number("angle_tolerance_deg", &s.stability.angle_tolerance_deg, Allowed::InLeftOpen(0.0, 180.0));
    f.Number("rate_tolerance_deg", &s.stability.rate_tolerance_deg, Allowed::Positive());
  });
  f.Section("thrusters", [&] {
    VisitThrusterFields(f, s.thrusters);
    // The minimum impulse bit must also fit into a control step.
    f.Check([&] { RequireInRange("thrusters.min_on_time", s.thrusters.min_on_time, 0.0, s.control_step); });
  });
  // Checked even when switched off: a bad value is a bad value.
  PlanarLabEffectsSpec& lab = s.lab_effects;
  f.Section("lab_effects", [&] {
    f.Flag("measurement_noise", &lab.measurement_noise);
    f.Number("position_noise_std", &lab.position_noise_std, Allowed::In(0.0, kMaxPositionNoiseStd));
    f.Number("angle_noise_std_deg", &lab.angle_noise_std_deg, Allowed::In(0.0, kMaxAngleNoiseStdDeg));
    // At least two frames per control step, so that a velocity can be fitted.
    f.Number("measurement_rate", &lab.measurement_rate,
             Allowed::In(2.0 / s.control_step, kMaxMeasurementRate));
    f.Flag("actuation_delay", &lab.actuation_delay);
    f.Number("delay", &lab.delay, Allowed::InRightOpen(0.0, s.control_step));
    f.Flag("floor_slope", &lab.floor_slope);
    f.Choice("slope_mode", &lab.slope_mode,
             {{"fixed", PlanarSlopeMode::kFixed}, {"random", PlanarSlopeMode::kRandom}});
    f.Number("slope_acceleration", &lab.slope_acceleration, Allowed::In(0.0, kMaxSlopeAcceleration));
    f.Number("slope_direction_deg", &lab.slope_direction_deg, Allowed::In(-360.0, 360.0));
  });
}

// The list as a callable, for ReadSpecFields, ValidateSpecFields and SpecFieldsToYaml.
inline constexpr auto kPlanarPlatformFields = [](auto& f, PlanarPlatformSpec& s) {
  VisitPlanarPlatformFields(f, s);
};

}  // namespace sloshdock::dynamics
