// The portable elementary functions against libm's long double versions (a reference more
// accurate than the double result), their special values and symmetries. Their point, giving
// the same bits on every processor, is checked by the CI runs of the shipped episodes under
// other glibc and OpenBLAS kernel choices (tests/CMakeLists.txt).
#include "sloshdock/common/portable_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

namespace {

namespace portable = sloshdock::portable;

// Error of `got` in units in the last place of the double nearest `reference`.
double UlpError(double got, long double reference) {
  const double nearest = static_cast<double>(reference);
  if (got == nearest) return 0.0;
  const double magnitude = std::fabs(nearest);
  const double ulp = std::nextafter(magnitude, std::numeric_limits<double>::infinity()) - magnitude;
  return static_cast<double>(std::fabs(static_cast<long double>(got) - reference) / ulp);
}

// Largest error over `samples` uniform draws in [lo, hi].
double MaxUlpError(const std::function<double(double)>& f, const std::function<long double(long double)>& reference,
                   double lo, double hi, int samples = 200000) {
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> draw(lo, hi);
  double worst = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double x = draw(engine);
    worst = std::max(worst, UlpError(f(x), reference(x)));
  }
  return worst;
}

// The header's accuracy claims: 4 units in the last place, and 4 + 2 |y log x| for Pow's
// exp(y log x) path (the largest |y log x| of the range).
constexpr double kMaxUlp = 4.0;
double PowBound(double y, double largest_abs_log_x) { return 4.0 + 2.0 * std::fabs(y) * largest_abs_log_x; }

struct Case {
  std::string name;
  std::function<double(double)> f;
  std::function<long double(long double)> reference;
  double lo;
  double hi;
  double bound = kMaxUlp;
};

TEST(PortableMath, WithinAFewUlpOfTheCorrectlyRoundedResult) {
  const std::vector<Case> cases = {
      {"Sin", portable::Sin, [](long double x) { return sinl(x); }, -10, 10},
      {"Sin far", portable::Sin, [](long double x) { return sinl(x); }, -1e5, 1e5},
      {"Cos", portable::Cos, [](long double x) { return cosl(x); }, -10, 10},
      {"Cos far", portable::Cos, [](long double x) { return cosl(x); }, -1e5, 1e5},
      {"Tan", portable::Tan, [](long double x) { return tanl(x); }, -1.5, 1.5},
      {"Exp", portable::Exp, [](long double x) { return expl(x); }, -700, 700},
      {"Exp near 0", portable::Exp, [](long double x) { return expl(x); }, -1, 1},
      {"Expm1", portable::Expm1, [](long double x) { return expm1l(x); }, -3, 3},
      {"Expm1 near 0", portable::Expm1, [](long double x) { return expm1l(x); }, -1e-4, 1e-4},
      {"Log", portable::Log, [](long double x) { return logl(x); }, 1e-3, 1e3},
      {"Log near 1", portable::Log, [](long double x) { return logl(x); }, 0.5, 2},
      {"Log1p", portable::Log1p, [](long double x) { return log1pl(x); }, -0.9, 5},
      {"Log1p near 0", portable::Log1p, [](long double x) { return log1pl(x); }, -1e-6, 1e-6},
      {"Log2", portable::Log2, [](long double x) { return log2l(x); }, 1e-3, 1e3},
      {"Atan", portable::Atan, [](long double x) { return atanl(x); }, -50, 50},
      {"Atan near 0", portable::Atan, [](long double x) { return atanl(x); }, -1, 1},
      {"Asin", portable::Asin, [](long double x) { return asinl(x); }, -1, 1},
      {"Acos", portable::Acos, [](long double x) { return acosl(x); }, -1, 1},
      {"Tanh", portable::Tanh, [](long double x) { return tanhl(x); }, -5, 5},
      {"Tanh near 0", portable::Tanh, [](long double x) { return tanhl(x); }, -1e-2, 1e-2},
      {"Sinh", portable::Sinh, [](long double x) { return sinhl(x); }, -5, 5},
      {"Cosh", portable::Cosh, [](long double x) { return coshl(x); }, -5, 5},
      {"Pow 0.359", [](double x) { return portable::Pow(x, 0.359); },
       [](long double x) { return powl(x, 0.359L); }, 1e-2, 1e3, PowBound(0.359, std::log(1e3))},
      {"Pow -2.7", [](double x) { return portable::Pow(x, -2.7); },
       [](long double x) { return powl(x, -2.7L); }, 0.1, 10, PowBound(-2.7, std::log(10.0))},
      {"Pow 1.5", [](double x) { return portable::Pow(x, 1.5); },
       [](long double x) { return powl(x, 1.5L); }, 1e-2, 1e3},
      {"Pow 3", [](double x) { return portable::Pow(x, 3.0); },
       [](long double x) { return powl(x, 3.0L); }, -10, 10},
  };
  for (const Case& c : cases) {
    EXPECT_LE(MaxUlpError(c.f, c.reference, c.lo, c.hi), c.bound) << c.name << " on [" << c.lo << ", " << c.hi << "]";
  }
  std::mt19937_64 engine(11);
  std::uniform_real_distribution<double> draw(-5, 5);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double y = draw(engine);
    const double x = draw(engine);
    worst = std::max(worst, UlpError(portable::Atan2(y, x), atan2l(y, x)));
  }
  EXPECT_LE(worst, kMaxUlp) << "Atan2";
}

TEST(PortableMath, SinCosIsSinAndCos) {
  for (double x : {-1e5, -7.0, -0.3, 0.0, 0.5, 0.7853981633974483, 2.0, 1e3}) {
    double s = 0.0;
    double c = 0.0;
    portable::SinCos(x, &s, &c);
    EXPECT_EQ(s, portable::Sin(x)) << x;
    EXPECT_EQ(c, portable::Cos(x)) << x;
  }
}

TEST(PortableMath, OddAndEvenSymmetriesHoldExactly) {
  std::mt19937_64 engine(3);
  std::uniform_real_distribution<double> draw(0.0, 20.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = draw(engine);
    EXPECT_EQ(portable::Sin(-x), -portable::Sin(x));
    EXPECT_EQ(portable::Cos(-x), portable::Cos(x));
    EXPECT_EQ(portable::Atan(-x), -portable::Atan(x));
    EXPECT_EQ(portable::Tanh(-x), -portable::Tanh(x));
    EXPECT_EQ(portable::Sinh(-x), -portable::Sinh(x));
    EXPECT_EQ(portable::Cosh(-x), portable::Cosh(x));
  }
}

TEST(PortableMath, SpecialValuesFollowC99) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(portable::Sin(inf)));
  EXPECT_TRUE(std::isnan(portable::Cos(nan)));
  EXPECT_TRUE(std::isnan(portable::Log(-1.0)));
  EXPECT_TRUE(std::isnan(portable::Asin(1.5)));
  EXPECT_TRUE(std::isnan(portable::Pow(-2.0, 0.5)));
  EXPECT_EQ(portable::Exp(inf), inf);
  EXPECT_EQ(portable::Exp(-inf), 0.0);
  EXPECT_EQ(portable::Exp(0.0), 1.0);
  EXPECT_EQ(portable::Exp(710.0), inf);
  EXPECT_EQ(portable::Expm1(-inf), -1.0);
  EXPECT_EQ(portable::Log(0.0), -inf);
  EXPECT_EQ(portable::Log(1.0), 0.0);
  EXPECT_EQ(portable::Log(inf), inf);
  EXPECT_EQ(portable::Log1p(-1.0), -inf);
  EXPECT_EQ(portable::Log2(1024.0), 10.0);
  EXPECT_EQ(portable::Pow(0.0, -1.0), inf);
  EXPECT_EQ(portable::Pow(-2.0, 17.0), -131072.0);
  EXPECT_EQ(portable::Pow(-2.0, 18.0), 262144.0);
  EXPECT_NEAR(portable::Pow(-2.0, 65.0) / -0x1.0p65, 1.0, 1e-14);  // past the squaring: sign from parity
  EXPECT_NEAR(portable::Pow(-2.0, 66.0) / 0x1.0p66, 1.0, 1e-14);
  EXPECT_EQ(portable::Pow(2.0, 0.5), std::sqrt(2.0));
  EXPECT_EQ(portable::Pow(nan, 0.0), 1.0);
  EXPECT_EQ(portable::Atan(inf), std::acos(0.0));
  EXPECT_EQ(portable::Atan2(0.0, -0.0), M_PI);
  EXPECT_EQ(portable::Atan2(-0.0, -1.0), -M_PI);
  EXPECT_TRUE(std::signbit(portable::Atan2(-0.0, 1.0)));
  EXPECT_EQ(portable::Atan2(1.0, 0.0), M_PI / 2);
  EXPECT_EQ(portable::Atan2(inf, -inf), 3 * M_PI / 4);
  EXPECT_EQ(portable::Acos(-1.0), M_PI);
  EXPECT_EQ(portable::Acos(1.0), 0.0);
  EXPECT_EQ(portable::Tanh(30.0), 1.0);
  EXPECT_EQ(portable::Tanh(-inf), -1.0);
  EXPECT_TRUE(std::signbit(portable::Tanh(-0.0)));
  EXPECT_EQ(portable::Cosh(0.0), 1.0);
  // sinh and cosh stay finite up to ~710.47 (past exp's overflow at 709.78).
  EXPECT_TRUE(std::isfinite(portable::Sinh(710.0)));
  EXPECT_TRUE(std::isfinite(portable::Cosh(-710.0)));
}

}  // namespace
