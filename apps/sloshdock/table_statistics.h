// Summary statistics of the CLI's result tables: mean +- sample standard deviation, and the
// success ratio's 95 % Wilson score interval.
#pragma once

#include <cmath>
#include <utility>
#include <vector>

namespace sloshdock::cli {

struct MeanStd {
  double mean = 0.0;
  double stddev = 0.0;  // sample standard deviation (0 for fewer than two values)
  int count = 0;
};

inline MeanStd ComputeMeanStd(const std::vector<double>& values) {
  MeanStd a;
  a.count = static_cast<int>(values.size());
  if (values.empty()) return a;
  for (double v : values) a.mean += v;
  a.mean /= values.size();
  for (double v : values) a.stddev += (v - a.mean) * (v - a.mean);
  a.stddev = values.size() > 1 ? std::sqrt(a.stddev / (values.size() - 1)) : 0.0;
  return a;
}

// 95 % Wilson score interval [low, high] of a ratio of `successes` in `trials` (> 0).
inline std::pair<double, double> WilsonInterval(int successes, int trials) {
  constexpr double z = 1.959963984540054;
  const double n = trials;
  const double p = successes / n;
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace sloshdock::cli
