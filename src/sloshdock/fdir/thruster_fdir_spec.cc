#include "sloshdock/fdir/thruster_fdir_spec.h"

#include "sloshdock/common/spec_fields.h"

namespace sloshdock::fdir {

namespace {

template <class Fields>
void VisitThrusterFdirFields(Fields& f, ThrusterFdirSpec& s) {
  f.Section("fdir", [&] {
    f.Flag("enabled", &s.enabled);
    f.Number("velocity_increment_noise", &s.velocity_increment_noise, Allowed::InLeftOpen(0.0, 1.0));
    f.Number("rate_increment_noise_deg", &s.rate_increment_noise_deg, Allowed::InLeftOpen(0.0, 10.0));
    f.Number("force_disturbance", &s.force_disturbance, Allowed::In(0.0, 100.0));
    f.Number("torque_disturbance", &s.torque_disturbance, Allowed::In(0.0, 100.0));
    f.Number("detection_threshold", &s.detection_threshold, Allowed::In(1.0, 1e6));
    f.Number("isolation_margin", &s.isolation_margin, Allowed::In(0.0, 1e6));
    f.Number("max_rate_deg_s", &s.max_rate_deg_s, Allowed::InLeftOpen(0.0, 360.0));
    f.Number("quiet_on_time", &s.quiet_on_time, Allowed::In(0.0, 1.0));
    f.Number("noise_memory", &s.noise_memory, Allowed::In(1.0, 1e6));
  });
}

constexpr auto kThrusterFdirFields = [](auto& f, ThrusterFdirSpec& s) { VisitThrusterFdirFields(f, s); };

}  // namespace

void ValidateThrusterFdirSpec(const ThrusterFdirSpec& spec) { ValidateSpecFields(spec, kThrusterFdirFields); }

void ReadThrusterFdirSpec(const ConfigNode& root, ThrusterFdirSpec* spec) {
  ReadSpecFields(root, spec, kThrusterFdirFields);
  ValidateThrusterFdirSpec(*spec);
}

std::string ThrusterFdirSpecToYaml(const ThrusterFdirSpec& spec) {
  return SpecFieldsToYaml(spec, kThrusterFdirFields);
}

std::string ThrusterFdirSpecToYamlUnlessDefault(const ThrusterFdirSpec& spec) {
  const std::string text = ThrusterFdirSpecToYaml(spec);
  return text == ThrusterFdirSpecToYaml(ThrusterFdirSpec()) ? std::string() : text;
}

}  // namespace sloshdock::fdir
