// Elementary functions that give the same bits on every x86-64 processor.
//
// glibc's libm picks, at run time, FMA/AVX2 variants of sin, cos, tan, exp, log, pow, atan,
// atan2, asin, acos, tanh, sinh, cosh, expm1, log1p and log2 when the processor has them, and
// those variants round differently in the last bit for some inputs (measured on Debian 12,
// glibc 2.36: every one of these functions differs on some of 4 million random inputs between
// the default and GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA). A last-bit difference in the
// physics or in a policy grows over a 10 000-step episode, so everything that flies an episode
// calls these instead of std::.
//
// They are built only from operations that IEEE 754 rounds exactly (+, -, *, /, sqrt) and
// exact ones (frexp, ldexp, nearbyint, fabs), in one fixed order, in one translation unit
// compiled with -ffp-contract=off. Accuracy: within 4 units in the last place of the
// correctly rounded result (Pow: see there) (tests/sloshdock/common/portable_math_test.cc measures it against
// libm). Argument reduction for Sin/Cos/Tan is exact for |x| < 1.6e6 rad and falls back to a
// less accurate (still deterministic) reduction beyond. Special values (NaN, infinities, signed
// zeros) follow C99 Annex F. std::sqrt, std::hypot, std::fmod, std::cbrt and std::exp2 give the
// same bits everywhere already (sqrt and fmod are exact; the others have no variants) and are
// used as they are.
#pragma once

namespace sloshdock::portable {

double Sin(double x);
double Cos(double x);
// sin(x) and cos(x) with one argument reduction.
void SinCos(double x, double* sin_x, double* cos_x);
double Tan(double x);

double Exp(double x);
// exp(x) - 1, accurate near 0.
double Expm1(double x);
double Log(double x);
// log(1 + x), accurate near 0.
double Log1p(double x);
double Log2(double x);
// x^y: repeated squaring for integer |y| <= 64 (times sqrt(x) for half-integers), otherwise
// exp(y log x), which magnifies the rounding of y log x by |y log x|: within 4 + 2 |y log x|
// units in the last place there.
double Pow(double x, double y);

double Atan(double x);
double Atan2(double y, double x);
double Asin(double x);
double Acos(double x);

double Tanh(double x);
double Sinh(double x);
double Cosh(double x);

}  // namespace sloshdock::portable
