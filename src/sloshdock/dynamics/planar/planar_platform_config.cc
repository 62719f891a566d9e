#include "sloshdock/dynamics/planar/planar_platform_config.h"

#include <cmath>
#include <string>
#include <vector>

#include "sloshdock/common/error.h"
#include "sloshdock/dynamics/planar/planar_platform_fields.h"

namespace sloshdock::dynamics {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Reads a list of exactly two numbers into (*first, *second), if the key is present.
void ReadPair(const ConfigNode& node, const std::string& key, double* first, double* second) {
  if (!node.Has(key)) return;
  std::vector<double> numbers;
  node.Read(key, &numbers);
  if (numbers.size() != 2) {
    throw InputError("field '" + node.PathOf(key) + "' has " + std::to_string(numbers.size()) +
                     " entries: allowed exactly 2");
  }
  *first = numbers[0];
  *second = numbers[1];
}

}  // namespace

void ReadPlanarPlatformSpec(const ConfigNode& root, PlanarPlatformSpec* spec) {
  SLOSHDOCK_ASSERT(spec != nullptr, "ReadPlanarPlatformSpec needs a spec");
  ReadSpecFields(root, spec, kPlanarPlatformFields);
  ValidatePlanarPlatformSpec(*spec);
}

void ReadPlanarInitialState(const ConfigNode& root, const PlanarPlatformSpec& spec,
                            PlanarVector* x0) {
  SLOSHDOCK_ASSERT(x0 != nullptr, "ReadPlanarInitialState needs a state");
  if (!root.Has("initial_state")) return;
  const ConfigNode node = root.Child("initial_state");
  ReadPair(node, "position", &(*x0)(0), &(*x0)(1));
  ReadPair(node, "velocity", &(*x0)(3), &(*x0)(4));
  if (node.Has("angle_deg")) {
    double angle_deg = 0.0;
    node.Read("angle_deg", &angle_deg);
    (*x0)(2) = angle_deg * kDegToRad;
  }
  if (node.Has("rate_deg")) {
    double rate_deg = 0.0;
    node.Read("rate_deg", &rate_deg);
    (*x0)(5) = rate_deg * kDegToRad;
  }

  // The start must be on the floor (centred on the target).
  const double half_x = 0.5 * spec.floor_length_x;
  const double half_y = 0.5 * spec.floor_length_y;
  RequireInRange(node.PathOf("position") + "[0]", (*x0)(0), -half_x, half_x);
  RequireInRange(node.PathOf("position") + "[1]", (*x0)(1), -half_y, half_y);
}

}  // namespace sloshdock::dynamics
