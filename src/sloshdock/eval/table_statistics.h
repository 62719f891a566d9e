// Summary statistics of the CLI's result tables: mean +- sample standard deviation, and the
// success ratio's 95 % Wilson score interval.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace sloshdock::eval {

// NaN mean and std for no values (JSON writes them as null, tables as "-"): a metric over no
// successful episode is missing, not zero.
struct MeanStd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double stddev = std::numeric_limits<double>::quiet_NaN();  // sample std (0 for one value)
  int count = 0;
};

inline MeanStd ComputeMeanStd(const std::vector<double>& values) {
  MeanStd a;
  a.count = static_cast<int>(values.size());
  if (values.empty()) return a;
  a.mean = 0.0;
  for (double v : values) a.mean += v;
  a.mean /= values.size();
  double squares = 0.0;
  for (double v : values) squares += (v - a.mean) * (v - a.mean);
  a.stddev = values.size() > 1 ? std::sqrt(squares / (values.size() - 1)) : 0.0;
  return a;
}

// "mean +- std" with `digits` decimals, or "-" for a metric over no values.
inline std::string FormatMeanStd(const MeanStd& a, int digits) {
  if (a.count == 0) return "-";
  return fmt::format("{:.{}f} +- {:.{}f}", a.mean, digits, a.stddev, digits);
}

// "r % (low-high)" for a ratio and its interval, in percent with one decimal.
inline std::string FormatRatio(double ratio, double low, double high) {
  return fmt::format("{:.1f} % ({:.1f}-{:.1f})", 100.0 * ratio, 100.0 * low, 100.0 * high);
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

}  // namespace sloshdock::eval
