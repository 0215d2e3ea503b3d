#pragma once
// log1p and the first-quadrant atan2 for the roughness measures' inner loops. glibc's correctly rounded atan2 and
// log1p cost about 25 and 14 ns a call on this project's machines, most of the measures' time; these are a
// division and a dozen multiply-adds without branches, so GCC vectorises the loops that call them when it may
// evaluate both sides of a selection (-fno-trapping-math, as src/roughness.cpp is compiled).
// Both stay within a few units in the last place of the exact value (tests/test_roughness.cpp compares them
// with libm over a million arguments each). The coefficients come from tools/fit_fast_math.py.
//
// Range reductions (textbook):
//   log(2^k m) = k ln 2 + 2 atanh(s), s = (m - 1)/(m + 1), m in [sqrt(1/2), sqrt(2)), so |s| <= 3 - 2 sqrt 2;
//   atan(a) = pi/4 + atan((a - 1)/(a + 1)) for a in (tan(pi/8), 1], so the polynomial's argument is below tan(pi/8).
// Polynomials: Chebyshev fits (mpmath.chebyfit, 50 digits, coefficients rounded to double) of
//   Q(w) = (2 atanh(sqrt w) - 2 sqrt w) / w^(3/2) on [0, (3 - 2 sqrt 2)^2], degree 6 (log error below 1e-17 rel.),
//   P(w) = (atan(sqrt w) / sqrt w - 1) / w      on [0, tan^2(pi/8)],       degree 10 (atan error below 1e-17 rel.).

#include <bit>
#include <cstdint>

namespace rugosa::detail {

/// log(1 + u) for u >= 0 (finite), within a few ulp. NaN gives NaN.
inline double log1p_nonnegative(double u) {
  constexpr double kLn2Hi = 0x1.62e42fef00000p-1;  // ln 2 to 33 bits: k * kLn2Hi is exact for |k| < 2^20
  constexpr double kLn2Lo = 7.440617110012397e-11;  // ln 2 - kLn2Hi
  constexpr double kSqrt2 = 1.4142135623730951;
  const double y = 1.0 + u;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(y);
  // y = 2^k m with m in [1, 2); k as a double without an integer conversion (SSE2 has none for 64 bits):
  // 2^52 + biased exponent, minus 2^52 + 1023.
  double k = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ull) - 4503599627371519.0;
  double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
  // Both sides are computed and one is selected, so that the loop has no branch and vectorises.
  const bool high = m > kSqrt2;
  const double half_m = 0.5 * m, k_plus_1 = k + 1.0;
  m = high ? half_m : m;
  k = high ? k_plus_1 : k;
  const double s = (m - 1.0) / (m + 1.0), w = s * s;
  const double q =
      0.666666666666667 +
      w * (0.39999999999899505 +
           w * (0.28571428625975487 +
                w * (0.2222221113479508 + w * (0.18182889125261723 + w * (0.15331721600556042 + w * 0.14616449685043406)))));
  // y - 1 and u - (y - 1) are exact for y >= 1, so c is what rounding 1 + u lost, relative to y.
  const double c = (u - (y - 1.0)) / y;
  return k * kLn2Hi + (2.0 * s + (s * w * q + (k * kLn2Lo + c)));
}

/// atan2(y, x) for y >= 0 and x >= 0, in [0, pi/2], within a few ulp; 0 when both are 0.
inline double atan2_first_quadrant(double y, double x) {
  constexpr double kTanPi8 = 0.41421356237309503, kPi4 = 0.7853981633974483, kPi2 = 1.5707963267948966;
  const bool steep = y > x;  // atan(y/x) = pi/2 - atan(x/y)
  const double num = steep ? x : y, den = steep ? y : x;
  const bool far = num > kTanPi8 * den;  // a = num/den in (tan(pi/8), 1]: reduce around pi/4
  const double difference = num - den, sum = num + den;  // both computed, one selected: no branch
  const double top = far ? difference : num, bottom = far ? sum : den;
  const double z = top / (bottom > 0 ? bottom : 1.0), w = z * z;
  const double p =
      -0.3333333333333333 +
      w * (0.1999999999999552 +
           w * (-0.14285714284666542 +
                w * (0.11111111015256361 +
                     w * (-0.09090904578123903 +
                          w * (0.07692183190826087 +
                               w * (-0.06664511447381948 +
                                    w * (0.0585814891280221 +
                                         w * (-0.0508544973794026 + w * (0.03923165829558719 + w * -0.01917688711906226)))))))));
  const double t = z + z * (w * p), around_pi4 = kPi4 + t, reduced = far ? around_pi4 : t;
  const double complement = kPi2 - reduced;
  return steep ? complement : reduced;
}

}  // namespace rugosa::detail
