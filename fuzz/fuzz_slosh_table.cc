// The slosh table CSV (`tank.slosh_table`, `eval --slosh-table`, faults.slosh.table;
// dynamics::SpherePendulumTable::Parse). An accepted table is then used as BuildSloshParams uses
// it: every column interpolated inside and outside its volume-fraction range, which must give
// finite values (the table's values are finite and positive).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "sloshdock/dynamics/slosh/sphere_pendulum_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = sloshdock::fuzz::AsString(data, size);
  sloshdock::fuzz::RefusingBadInput([&]() {
    const auto table = sloshdock::dynamics::SpherePendulumTable::Parse(text, "slosh_table.csv");
    FUZZ_CHECK(table.rows().size() >= 2, "an accepted table has two rows or more");
    const double first = table.rows().front().volume_fraction;
    const double last = table.rows().back().volume_fraction;
    for (const double v : {0.0, 1e-3, 0.1, 0.5, 0.9, 0.999, 1.0, first, last, 0.5 * (first + last),
                           std::nextafter(last, 0.0), 2.0 * last + 1.0}) {
      FUZZ_CHECK(std::isfinite(table.SloshMassFraction(v)), "interpolated slosh mass fraction");
      FUZZ_CHECK(std::isfinite(table.LengthOverRadius(v)), "interpolated pendulum length");
      FUZZ_CHECK(std::isfinite(table.FrequencyParameter(v)), "interpolated frequency parameter");
      FUZZ_CHECK(std::isfinite(table.DampingExponent(v)), "interpolated damping exponent");
      FUZZ_CHECK(std::isfinite(table.QuadraticDamping(v)), "interpolated quadratic damping");
      if (table.has_damping_ratio()) {
        FUZZ_CHECK(std::isfinite(table.DampingRatio(v)), "interpolated damping ratio");
      }
    }
  });
  return 0;
}
