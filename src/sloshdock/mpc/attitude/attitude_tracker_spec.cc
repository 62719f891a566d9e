#include "sloshdock/mpc/attitude/attitude_tracker_spec.h"

#include "sloshdock/common/spec_fields.h"

namespace sloshdock::mpc {

namespace {

template <class Fields>
void VisitAttitudeTrackerFields(Fields& f, AttitudeTrackerSpec& s) {
  f.Section("attitude", [&] {
    f.Number("bandwidth", &s.bandwidth, Allowed::In(1e-4, 10.0));
    f.Number("damping", &s.damping, Allowed::In(0.1, 5.0));
    f.Number("max_torque_fraction", &s.max_torque_fraction, Allowed::InOpen(0.0, 1.0));
  });
}

constexpr auto kAttitudeTrackerFields = [](auto& f, AttitudeTrackerSpec& s) { VisitAttitudeTrackerFields(f, s); };

}  // namespace

void ValidateAttitudeTrackerSpec(const AttitudeTrackerSpec& spec) {
  ValidateSpecFields(spec, kAttitudeTrackerFields);
}

void ReadAttitudeTrackerSpec(const ConfigNode& root, AttitudeTrackerSpec* spec) {
  ReadSpecFields(root, spec, kAttitudeTrackerFields);
  ValidateAttitudeTrackerSpec(*spec);
}

std::string AttitudeTrackerSpecToYaml(const AttitudeTrackerSpec& spec) {
  return SpecFieldsToYaml(spec, kAttitudeTrackerFields);
}

}  // namespace sloshdock::mpc
