// Portable elementary functions (see the header for why). Every polynomial below is the Taylor
// series of the function on the reduced interval, taken to the term that falls below half a
// unit in the last place there, and evaluated by Horner's rule in one fixed order. This file is
// compiled with -ffp-contract=off (the project-wide flag, CMakeLists.txt): no multiply-add fusion.
#include "sloshdock/common/portable_math.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace sloshdock::portable {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// pi/2 in three parts of 33, 33 and 53 bits: k * kPio2Part1 and k * kPio2Part2 are exact for
// |k| < 2^20.
constexpr double kPio2Part1 = 0x1.921fb54400000p+0;
constexpr double kPio2Part2 = 0x1.0b4611a600000p-34;
constexpr double kPio2Part3 = 0x1.3198a2e037073p-69;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
// Largest |x| whose reduction by the three parts is exact (2^19 quadrants).
constexpr double kExactReductionLimit = 0x1.0p19 * 0x1.921fb54442d18p+0;

// pi, pi/2 and pi/6 as a double plus the rounding remainder.
constexpr double kPi = 0x1.921fb54442d18p+1;
constexpr double kPiLo = 0x1.1a62633145c07p-53;
constexpr double kPio2 = 0x1.921fb54442d18p+0;
constexpr double kPio2Lo = 0x1.1a62633145c07p-54;
constexpr double kPio4 = 0x1.921fb54442d18p-1;
constexpr double kPio6 = 0x1.0c152382d7366p-1;
constexpr double kPio6Lo = -0x1.ee6913347c2a6p-55;
constexpr double kSqrt3 = 0x1.bb67ae8584caap+0;
constexpr double kTanPiOver12 = 0x1.126145e9ecd56p-2;  // 2 - sqrt(3)

// ln 2 as a 32-bit head (k * kLn2Hi exact for |k| < 2^21) and a tail; 1 / ln 2.
constexpr double kLn2Hi = 0x1.62e42fee00000p-1;
constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
constexpr double kInvLn2 = 0x1.71547652b82fep+0;
constexpr double kSqrtHalf = 0x1.6a09e667f3bcdp-1;

// exp overflows above this and underflows to zero below the second.
constexpr double kExpOverflow = 0x1.62e42fefa39efp+9;   // 709.78...
constexpr double kExpUnderflow = -0x1.74910d52d3051p+9; // -745.13...

// n! for n <= 20, exact in double.
constexpr double Factorial(int n) { return n <= 1 ? 1.0 : n * Factorial(n - 1); }

// sin r = r + r z (s[0] + z (s[1] + ...)), z = r^2, |r| <= pi/4: s[k] = (-1)^(k+1) / (2k+3)!.
constexpr double kSin[] = {-1.0 / Factorial(3),  1.0 / Factorial(5),  -1.0 / Factorial(7),
                           1.0 / Factorial(9),   -1.0 / Factorial(11), 1.0 / Factorial(13),
                           -1.0 / Factorial(15), 1.0 / Factorial(17),  -1.0 / Factorial(19)};
// cos r = 1 - z/2 + z^2 (c[0] + z (c[1] + ...)): c[k] = (-1)^k / (2k+4)!.
constexpr double kCos[] = {1.0 / Factorial(4),   -1.0 / Factorial(6), 1.0 / Factorial(8),
                           -1.0 / Factorial(10), 1.0 / Factorial(12), -1.0 / Factorial(14),
                           1.0 / Factorial(16),  -1.0 / Factorial(18), 1.0 / Factorial(20)};
// expm1 r = r (1 + r (e[0] + r (e[1] + ...))), |r| <= ln2/2: e[k] = 1 / (k+2)!.
constexpr double kExpm1[] = {1.0 / Factorial(2),  1.0 / Factorial(3),  1.0 / Factorial(4),
                             1.0 / Factorial(5),  1.0 / Factorial(6),  1.0 / Factorial(7),
                             1.0 / Factorial(8),  1.0 / Factorial(9),  1.0 / Factorial(10),
                             1.0 / Factorial(11), 1.0 / Factorial(12), 1.0 / Factorial(13),
                             1.0 / Factorial(14)};

// nearbyint(v) for |v| < 2^51 without a library call: adding and subtracting 1.5 * 2^52 rounds
// to an integer in the current (round-to-nearest-even) mode, exactly as nearbyint does.
double RoundToInteger(double v) {
  constexpr double kShifter = 0x1.8p52;
  return (v + kShifter) - kShifter;
}

// ldexp(v, k) without a library call where 2^k is a normal double: one multiplication by an
// exact power of two rounds the same way ldexp does (exact, or one rounding to a subnormal).
double ScaleByPowerOfTwo(double v, int k) {
  if (k < -1022 || k > 1023) return std::ldexp(v, k);
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double power = 0.0;
  std::memcpy(&power, &bits, sizeof power);
  return v * power;
}

template <int N>
double Horner(const double (&c)[N], double z) {
  double p = c[N - 1];
  for (int k = N - 2; k >= 0; --k) p = c[k] + z * p;
  return p;
}

// sin and cos of r in [-pi/4, pi/4].
double SinKernel(double r) {
  const double z = r * r;
  return r + r * z * Horner(kSin, z);
}
double CosKernel(double r) {
  const double z = r * r;
  const double half_z = 0.5 * z;
  const double w = 1.0 - half_z;
  // ((1 - w) - half_z) is the rounding error of w, added back.
  return w + (((1.0 - w) - half_z) + z * z * Horner(kCos, z));
}

// x = k pi/2 + r with |r| <= ~pi/4; returns k mod 4.
int ReduceQuarterPi(double x, double* r) {
  if (std::fabs(x) <= kPio4) {
    *r = x;
    return 0;
  }
  if (std::fabs(x) < kExactReductionLimit) {
    const double k = RoundToInteger(x * kTwoOverPi);
    *r = ((x - k * kPio2Part1) - k * kPio2Part2) - k * kPio2Part3;
    const long long quadrant = static_cast<long long>(k);
    return static_cast<int>(quadrant & 3);
  }
  // Huge arguments: reduce by 2 pi exactly in floating point (fmod is exact), then again. The
  // error grows with |x| / (2 pi) times pi's rounding, so this is deterministic, not accurate.
  const double y = std::fmod(x, 2.0 * kPi);
  return ReduceQuarterPi(y, r);
}

// expm1 of r in [-ln2/2, ln2/2].
double Expm1Kernel(double r) { return r * (1.0 + r * Horner(kExpm1, r)); }

// x = k ln2 + r, |r| <= ln2/2 (plus rounding).
double ReduceLn2(double x, int* k) {
  const double kd = RoundToInteger(x * kInvLn2);
  *k = static_cast<int>(kd);
  return (x - kd * kLn2Hi) - kd * kLn2Lo;
}

// atan t = t + t z (a[0] + z (a[1] + ...)) for |t| <= 2 - sqrt(3), z = t^2 <= 0.0718:
// a[k] = (-1)^(k+1) / (2k+3), to z^16.
constexpr double kAtan[] = {-1.0 / 3,  1.0 / 5,  -1.0 / 7,  1.0 / 9,  -1.0 / 11, 1.0 / 13,
                            -1.0 / 15, 1.0 / 17, -1.0 / 19, 1.0 / 21, -1.0 / 23, 1.0 / 25,
                            -1.0 / 27, 1.0 / 29, -1.0 / 31, 1.0 / 33};
double AtanKernel(double t) {
  const double z = t * t;
  return t + t * z * Horner(kAtan, z);
}

// atan of t >= 0.
double AtanNonNegative(double t) {
  if (t > 1.0) {
    // atan t = pi/2 - atan(1/t).
    return kPio2 - (AtanNonNegative(1.0 / t) - kPio2Lo);
  }
  if (t > kTanPiOver12) {
    // atan t = pi/6 + atan((t sqrt3 - 1) / (t + sqrt3)).
    const double u = (t * kSqrt3 - 1.0) / (t + kSqrt3);
    return kPio6 + (AtanKernel(u) + kPio6Lo);
  }
  return AtanKernel(t);
}

// Odd Taylor form of atan for |u| <= 2 - sqrt(3) including negative u.
double AtanSigned(double u) { return u < 0.0 ? -AtanNonNegative(-u) : AtanNonNegative(u); }

// 2 atanh s = 2 s + s z (l[0] + z (l[1] + ...)), z = s^2 <= 0.0295: l[k] = 2 / (2k+3), to z^12.
constexpr double kLogAtanh[] = {2.0 / 3,  2.0 / 5,  2.0 / 7,  2.0 / 9,  2.0 / 11, 2.0 / 13,
                                2.0 / 15, 2.0 / 17, 2.0 / 19, 2.0 / 21, 2.0 / 23, 2.0 / 25};

// log of m in [sqrt(1/2), sqrt(2)) plus e ln2: with f = m - 1 and s = f / (2 + f),
// log m = 2 atanh s = f - (f^2/2 - s (f^2/2 + R)), R = 2 (z/3 + z^2/5 + ...), z = s^2 <= 0.0295.
double LogReduced(double m, int e) {
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double r = z * Horner(kLogAtanh, z);
  const double half_f2 = 0.5 * f * f;
  const double ed = e;
  return ed * kLn2Hi - ((half_f2 - (s * (half_f2 + r) + ed * kLn2Lo)) - f);
}

}  // namespace

void SinCos(double x, double* sin_x, double* cos_x) {
  if (!std::isfinite(x)) {
    *sin_x = *cos_x = kNaN;
    return;
  }
  double r = 0.0;
  const int q = ReduceQuarterPi(x, &r);
  const double s = SinKernel(r);
  const double c = CosKernel(r);
  switch (q) {
    case 0: *sin_x = s; *cos_x = c; break;
    case 1: *sin_x = c; *cos_x = -s; break;
    case 2: *sin_x = -s; *cos_x = -c; break;
    default: *sin_x = -c; *cos_x = s; break;
  }
}

double Sin(double x) {
  if (!std::isfinite(x)) return kNaN;
  double r = 0.0;
  const int q = ReduceQuarterPi(x, &r);
  switch (q) {
    case 0: return SinKernel(r);
    case 1: return CosKernel(r);
    case 2: return -SinKernel(r);
    default: return -CosKernel(r);
  }
}

double Cos(double x) {
  if (!std::isfinite(x)) return kNaN;
  double r = 0.0;
  const int q = ReduceQuarterPi(x, &r);
  switch (q) {
    case 0: return CosKernel(r);
    case 1: return -SinKernel(r);
    case 2: return -CosKernel(r);
    default: return SinKernel(r);
  }
}

double Tan(double x) {
  if (!std::isfinite(x)) return kNaN;
  double r = 0.0;
  const int q = ReduceQuarterPi(x, &r);
  const double s = SinKernel(r);
  const double c = CosKernel(r);
  return (q & 1) ? -c / s : s / c;
}

double Exp(double x) {
  if (std::isnan(x)) return x;
  if (x > kExpOverflow) return kInf;
  if (x < kExpUnderflow) return 0.0;
  int k = 0;
  const double r = ReduceLn2(x, &k);
  return ScaleByPowerOfTwo(1.0 + Expm1Kernel(r), k);
}

double Expm1(double x) {
  if (std::isnan(x)) return x;
  if (x > kExpOverflow) return kInf;
  if (x < -40.0) return -1.0;  // e^-40 is below half an ulp of 1
  int k = 0;
  const double r = ReduceLn2(x, &k);
  const double p = Expm1Kernel(r);
  if (k == 0) return p;
  // 2^k (1 + p) - 1 = 2^k (p + (1 - 2^-k)); 1 - 2^-k is exact for 1 <= k <= 52.
  if (k >= 1 && k <= 52) return ScaleByPowerOfTwo(p + (1.0 - ScaleByPowerOfTwo(1.0, -k)), k);
  return ScaleByPowerOfTwo(1.0 + p, k) - 1.0;
}

double Log(double x) {
  if (std::isnan(x)) return x;
  if (x < 0.0) return kNaN;
  if (x == 0.0) return -kInf;
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  return LogReduced(m, e);
}

double Log1p(double x) {
  if (std::isnan(x)) return x;
  if (x < -1.0) return kNaN;
  if (x == -1.0) return -kInf;
  if (std::isinf(x)) return x;
  const double u = 1.0 + x;
  if (u == 1.0) return x;
  // log(u) (x / (u - 1)) corrects for the rounding of 1 + x (Goldberg).
  return Log(u) * (x / (u - 1.0));
}

double Log2(double x) {
  if (x > 0.0 && std::isfinite(x)) {
    int e = 0;
    const double m = std::frexp(x, &e);
    if (m == 0.5) return e - 1;  // exact powers of two stay exact
  }
  return Log(x) * kInvLn2;
}

double Pow(double x, double y) {
  if (y == 0.0 || x == 1.0) return 1.0;
  if (std::isnan(x) || std::isnan(y)) return kNaN;
  const bool y_integer = std::isfinite(y) && std::nearbyint(y) == y;
  if (y_integer && std::fabs(y) <= 64.0) {
    // Exact-order repeated squaring.
    long long n = static_cast<long long>(std::fabs(y));
    double base = x;
    double result = 1.0;
    while (n > 0) {
      if (n & 1) result *= base;
      n >>= 1;
      if (n > 0) base *= base;
    }
    return y < 0.0 ? 1.0 / result : result;
  }
  // Half-integer powers of x >= 0: x^n sqrt(x), exact up to the squaring's rounding.
  if (x >= 0.0 && std::isfinite(y) && std::fabs(y) <= 64.0 && std::nearbyint(2.0 * y) == 2.0 * y) {
    const double root = std::sqrt(x);
    const double whole = Pow(x, y > 0.0 ? y - 0.5 : y + 0.5);
    return y > 0.0 ? whole * root : whole / root;
  }
  if (x == -1.0 && std::isinf(y)) return 1.0;
  double magnitude = std::fabs(x);
  bool negative = false;
  if (x < 0.0) {
    if (!y_integer) return kNaN;
    // An odd integer power keeps the sign (|y| > 64 here: test the parity on y / 2).
    negative = std::nearbyint(0.5 * y) != 0.5 * y;
  }
  if (magnitude == 0.0) return y > 0.0 ? 0.0 : kInf;
  const double r = Exp(y * Log(magnitude));
  return negative ? -r : r;
}

double Atan(double x) {
  if (std::isnan(x)) return x;
  if (std::isinf(x)) return x > 0.0 ? kPio2 : -kPio2;
  return AtanSigned(x);
}

double Atan2(double y, double x) {
  if (std::isnan(x) || std::isnan(y)) return kNaN;
  const bool y_negative = std::signbit(y);
  const double pi = y_negative ? -kPi : kPi;
  const double half_pi = y_negative ? -kPio2 : kPio2;
  if (y == 0.0) {
    // atan2(+-0, x): +-0 for x > 0 or +0, +-pi for x < 0 or -0.
    if (std::signbit(x)) return pi;
    return y;
  }
  if (x == 0.0) return half_pi;
  if (std::isinf(x)) {
    if (std::isinf(y)) {
      const double quarter = x > 0.0 ? kPio4 : 3.0 * kPio4;
      return y_negative ? -quarter : quarter;
    }
    return x > 0.0 ? (y_negative ? -0.0 : 0.0) : pi;
  }
  if (std::isinf(y)) return half_pi;
  const double a = Atan(y / x);
  if (x > 0.0) return a;
  // x < 0: shift by +-pi, with pi's rounding remainder added first.
  return y_negative ? (a - kPiLo) - kPi : (a + kPiLo) + kPi;
}

double Asin(double x) {
  if (std::isnan(x)) return x;
  if (std::fabs(x) > 1.0) return kNaN;
  return Atan2(x, std::sqrt((1.0 - x) * (1.0 + x)));
}

double Acos(double x) {
  if (std::isnan(x)) return x;
  if (std::fabs(x) > 1.0) return kNaN;
  // acos x = 2 atan(sqrt((1 - x) / (1 + x))), written with atan2 to keep x = -1 exact (pi).
  return 2.0 * Atan2(std::sqrt(1.0 - x), std::sqrt(1.0 + x));
}

double Tanh(double x) {
  if (std::isnan(x)) return x;
  const double t = std::fabs(x);
  double r = 0.0;
  if (t > 22.0) {
    r = 1.0;  // 1 - tanh(22) is below half an ulp of 1
  } else if (t < 0x1.0p-28) {
    return x;
  } else {
    const double e = Expm1(2.0 * t);
    r = e / (e + 2.0);
  }
  return std::signbit(x) ? -r : r;
}

double Sinh(double x) {
  if (std::isnan(x)) return x;
  const double t = std::fabs(x);
  double r = 0.0;
  if (t < 0x1.0p-28) {
    return x;
  } else if (t < 22.0) {
    // (e^t - e^-t) / 2 with e = e^t - 1: (e + e / (e + 1)) / 2.
    const double e = Expm1(t);
    r = 0.5 * (e + e / (e + 1.0));
  } else if (t < kExpOverflow) {
    r = 0.5 * Exp(t);
  } else {
    const double w = Exp(0.5 * t);  // e^t / 2 = (w / 2) w, finite up to t ~ 710.47
    r = (0.5 * w) * w;
  }
  return std::signbit(x) ? -r : r;
}

double Cosh(double x) {
  if (std::isnan(x)) return x;
  const double t = std::fabs(x);
  if (t < 0.5) {
    // 1 + e^2 / (2 (1 + e)) with e = e^t - 1: accurate near 1.
    const double e = Expm1(t);
    return 1.0 + (e * e) / (2.0 * (1.0 + e));
  }
  if (t < 22.0) {
    const double e = Exp(t);
    return 0.5 * e + 0.5 / e;
  }
  if (t < kExpOverflow) return 0.5 * Exp(t);
  const double w = Exp(0.5 * t);
  return (0.5 * w) * w;
}

}  // namespace sloshdock::portable
