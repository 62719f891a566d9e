#include "sloshdock/mpc/docking/mpc_spec.h"

#include <cmath>

#include "sloshdock/common/error.h"
#include "sloshdock/common/spec_fields.h"
#include "sloshdock/mpc/qp/horizon_timing.h"

namespace sloshdock::mpc {

const char* ToString(HorizonMode mode) {
  switch (mode) {
    case HorizonMode::kReceding: return "receding";
    case HorizonMode::kShrinking: return "shrinking";
    case HorizonMode::kArrival: return "arrival";
  }
  return "receding";
}

const char* ToString(InputCost cost) {
  return cost == InputCost::kQuadratic ? "quadratic" : "l1";
}

const char* ToString(QpBackend backend) {
  return backend == QpBackend::kRiccatiIpm ? "riccati" : "ipopt";
}

namespace {

// The fields of the `mpc` section, in the order of configs/mpc.yaml (the horizon timing and the
// transfer's re-plan period are checked together after the walk).
template <class Fields>
void VisitMpcFields(Fields& f, MpcSpec& s) {
  f.Section("mpc", [&] {
    f.Number("horizon", &s.horizon);
    f.Number("stage_dt", &s.stage_dt);
    f.Number("replan_period", &s.replan_period);
    f.Choice("mode", &s.mode, {{"receding", HorizonMode::kReceding}, {"shrinking", HorizonMode::kShrinking}});
    f.Number("docking_time", &s.docking_time, Allowed::Positive());
    f.Number("max_force", &s.max_force, Allowed::Positive());
    f.Number("position_weight", &s.position_weight, Allowed::Positive());
    f.Number("velocity_weight", &s.velocity_weight, Allowed::NonNegative());
    f.Number("force_weight", &s.force_weight, Allowed::Positive());
    f.Choice("input_cost", &s.input_cost, {{"quadratic", InputCost::kQuadratic}, {"l1", InputCost::kL1}});
    f.Choice("approach_input_cost", &s.approach_input_cost,
             {{"quadratic", InputCost::kQuadratic}, {"l1", InputCost::kL1}});
    f.Number("l1_force_weight", &s.l1_force_weight, Allowed::In(1e-6, 1e6));
    f.Number("l1_force_quadratic_weight", &s.l1_force_quadratic_weight, Allowed::In(1e-12, 1e3));
    f.Number("transfer_distance", &s.transfer_distance, Allowed::In(0.0, 1000.0));
    f.Number("transfer_speed", &s.transfer_speed, Allowed::In(1e-3, 1.0));
    f.Number("transfer_stage_dt", &s.transfer_stage_dt, Allowed::In(0.1, 1000.0));
    f.Number("transfer_horizon", &s.transfer_horizon, Allowed::In(2, 1000));
    f.Number("transfer_replan_period", &s.transfer_replan_period);
    f.Number("transfer_max_speed", &s.transfer_max_speed, Allowed::In(1e-3, 1.0));
    f.Number("transfer_tube_position", &s.transfer_tube_position, Allowed::In(1e-3, 100.0));
    f.Number("transfer_tube_speed", &s.transfer_tube_speed, Allowed::In(1e-5, 1.0));
    f.Number("gate_speed", &s.gate_speed, Allowed::In(0.0, 0.2));
    f.Number("gate_position_weight", &s.gate_position_weight, Allowed::In(1e-6, 1e6));
    f.Number("gate_velocity_weight", &s.gate_velocity_weight, Allowed::In(1e-6, 1e8));
    f.Number("terminal_weight_factor", &s.terminal_weight_factor, Allowed::In(1e-3, 1e6));
    f.Number("max_speed", &s.max_speed, Allowed::Positive());
    f.Number("slack_l1", &s.slack_l1, Allowed::Positive());
    f.Number("slack_l2", &s.slack_l2, Allowed::NonNegative());
    f.Number("activation_margin", &s.activation_margin, Allowed::NonNegative());
    f.Number("constraint_margin", &s.constraint_margin, Allowed::In(0.0, 10.0));
    f.Number("speed_margin", &s.speed_margin, Allowed::In(0.0, 0.9));
    f.Number("speed_box_axial_share", &s.speed_box_axial_share, Allowed::In(0.0, 0.99));
    f.Number("contact_speed", &s.contact_speed, Allowed::In(0.0, 0.05));
    f.Number("contact_overshoot", &s.contact_overshoot, Allowed::In(0.0, 5.0));
    f.Number("initial_rounds", &s.initial_rounds, Allowed::In(1, 20));
    f.Choice("solver", &s.backend, {{"riccati", QpBackend::kRiccatiIpm}, {"ipopt", QpBackend::kIpopt}});
    f.Number("solver_tolerance", &s.solver_tolerance, Allowed::In(1e-14, 1e-3));
    f.Number("max_iterations", &s.max_iterations, Allowed::In(1, 10000));
  });
}

constexpr auto kMpcFields = [](auto& f, MpcSpec& s) { VisitMpcFields(f, s); };

}  // namespace

void ValidateMpcSpec(const MpcSpec& s) {
  ValidateHorizonTiming(s.horizon, s.stage_dt, s.replan_period, 0.01, 100.0, true);
  ValidateSpecFields(s, kMpcFields);
  // The transfer's timing, checked as the planner's own but named as the transfer's.
  try {
    ValidateHorizonTiming(s.transfer_horizon, s.transfer_stage_dt, s.transfer_replan_period, 0.1,
                          1000.0, true);
  } catch (const InputError&) {
    ThrowOutOfRange("mpc.transfer_replan_period", s.transfer_replan_period,
                    "a whole multiple or a whole fraction of mpc.transfer_stage_dt = " +
                        FormatNumber(s.transfer_stage_dt) + " within the transfer horizon");
  }
}

void ReadMpcSpec(const ConfigNode& root, MpcSpec* spec) {
  ReadSpecFields(root, spec, kMpcFields);
  ValidateMpcSpec(*spec);
}

void PinPreFuelGuidanceDefaults(MpcSpec* spec) {
  spec->input_cost = InputCost::kQuadratic;
  spec->speed_box_axial_share = 0.0;
}

std::string MpcSpecToYaml(const MpcSpec& spec, const AttitudeTrackerSpec& attitude) {
  return SpecFieldsToYaml(spec, kMpcFields) + AttitudeTrackerSpecToYaml(attitude);
}

}  // namespace sloshdock::mpc
