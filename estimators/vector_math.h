#pragma once

// Elementary functions written for loops the compiler vectorises: no
// branches (selects only), no calls, no errno, every lane computed the same
// way, so a loop gives the same bits at any vector width (docs/performance.md,
// The particle filter's update). Accurate to a few units in the last place
// on the ranges their callers use; not a replacement for <cmath> elsewhere.

#include <bit>
#include <cstdint>
#include <limits>
#include <numbers>

namespace avoidlab::vector_math {

inline constexpr std::uint64_t kSignBit = std::uint64_t{1} << 63;

// e^x for x <= 709; 0 below -708 (where e^x would be subnormal).
// Cody-Waite reduction x = k ln 2 + r, |r| <= ln(2) / 2, then the Taylor
// series of e^r to degree 13 (its remainder below 2e-17 there) and 2^k put
// into the exponent bits.
inline double Exp(double x) {
  constexpr double kLog2e = std::numbers::log2e;
  // ln 2 split so that k * kLn2High is exact for |k| < 2^11.
  constexpr double kLn2High = 0x1.62e42fefa3800p-1;
  constexpr double kLn2Low = 0x1.ef35793c76730p-45;
  constexpr double kRoundMagic = 0x1.8p52;  // adding it rounds to an integer
  constexpr double kLowest = -708.0;
  const double clamped = x < kLowest ? kLowest : x;
  const double shifted = clamped * kLog2e + kRoundMagic;
  const double k = shifted - kRoundMagic;
  const double r = (clamped - k * kLn2High) - k * kLn2Low;
  double p = 1.0 / 6227020800.0;  // 1 / 13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low bits of `shifted` hold k in two's complement; k + 1023 in
  // [1, 2046] is the biased exponent of 2^k.
  const std::uint64_t biased = std::bit_cast<std::uint64_t>(shifted) + 1023;
  const double two_to_k = std::bit_cast<double>(biased << 52);
  const double value = p * two_to_k;
  return x < kLowest ? 0.0 : value;
}

// atan(y / x) in [-pi, pi] by quadrant, like std::atan2 for finite
// arguments off the origin (at it 0 with the sign of y; a NaN argument
// gives NaN). The ratio of the
// smaller to the larger magnitude t in [0, 1] is reduced to
// |u| <= tan(pi / 8) by atan t = pi/4 + atan((t - 1) / (t + 1)) above
// tan(pi / 8); atan u = u P(u^2) there, P of degree 10 fitted to atan(u)/u
// at the Chebyshev nodes (relative error below 3e-16 on the interval).
inline double Atan2(double y, double x) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTanPiOver8 = 0.41421356237309503;
  // Every operand is computed before it is selected: a select of ready
  // values vectorises where a conditional operation would not.
  const double ax =
      std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) & ~kSignBit);
  const double ay =
      std::bit_cast<double>(std::bit_cast<std::uint64_t>(y) & ~kSignBit);
  const bool steep = ay > ax;
  const double small = steep ? ax : ay;
  const double large = steep ? ay : ax;
  const double difference = small - large;
  const double sum = small + large;
  const bool reduce = small > kTanPiOver8 * large;
  const double numerator = reduce ? difference : small;
  const double denominator = reduce ? sum : large;
  // At the origin both are 0 and so is u.
  const double u = numerator / (denominator > 0.0 ? denominator : 1.0);
  const double s = u * u;
  double p = 0.021135373157693246;
  p = p * s - 0.04348052215716462;
  p = p * s + 0.056883492268090106;
  p = p * s - 0.06640233930429408;
  p = p * s + 0.07689953496306857;
  p = p * s - 0.09090773074808414;
  p = p * s + 0.11111106180455946;
  p = p * s - 0.14285714180976467;
  p = p * s + 0.1999999999885511;
  p = p * s - 0.3333333333332844;
  p = p * s + 1.0;
  const double base = reduce ? kPi / 4.0 : 0.0;
  const double flat = base + u * p;  // atan(small / large)
  const double first = kPi / 2.0 - flat;
  const double quadrant = steep ? first : flat;  // atan(ay / ax)
  const double left = kPi - quadrant;
  const double half = x < 0.0 ? left : quadrant;
  // The sign of y, -0 included.
  const double angle =
      std::bit_cast<double>(std::bit_cast<std::uint64_t>(half) |
                            (std::bit_cast<std::uint64_t>(y) & kSignBit));
  // NaN in, NaN out: x + y is NaN when either is.
  const double either = x + y;
  return either != either ? either : angle;
}

// ln x for positive normal x (0 < x < inf, not subnormal). x = m 2^e with
// m in [sqrt(1/2), sqrt(2)), then ln m = 2 atanh(f), f = (m - 1) / (m + 1),
// |f| < 0.1716, by its series to f^23 (remainder below 1e-19 there), and
// e ln 2 added in two parts.
inline double Log(double x) {
  constexpr double kLn2High = 0x1.62e42fefa3800p-1;
  constexpr double kLn2Low = 0x1.ef35793c76730p-45;
  constexpr double kSqrtHalf = 0.70710678118654752440;
  constexpr double kTwoTo52 = 0x1.0p52;
  constexpr std::uint64_t kExponentMask = std::uint64_t{0x7ff} << 52;
  constexpr std::uint64_t kOne = std::uint64_t{1023} << 52;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  // The biased exponent as a double, exactly: its bits under 2^52's.
  const double biased =
      std::bit_cast<double>((bits >> 52) |
                            std::bit_cast<std::uint64_t>(kTwoTo52)) -
      kTwoTo52;
  const double mantissa =
      std::bit_cast<double>((bits & ~kExponentMask) | kOne);  // [1, 2)
  const bool high = mantissa > 2.0 * kSqrtHalf;
  const double halved = 0.5 * mantissa;
  const double m = high ? halved : mantissa;
  const double e = biased - 1023.0 + (high ? 1.0 : 0.0);
  const double f = (m - 1.0) / (m + 1.0);
  const double f2 = f * f;
  double p = 1.0 / 23.0;
  p = p * f2 + 1.0 / 21.0;
  p = p * f2 + 1.0 / 19.0;
  p = p * f2 + 1.0 / 17.0;
  p = p * f2 + 1.0 / 15.0;
  p = p * f2 + 1.0 / 13.0;
  p = p * f2 + 1.0 / 11.0;
  p = p * f2 + 1.0 / 9.0;
  p = p * f2 + 1.0 / 7.0;
  p = p * f2 + 1.0 / 5.0;
  p = p * f2 + 1.0 / 3.0;
  // 2 atanh f = 2f + 2f^3 P(f^2), the leading 2f kept apart.
  const double tail = 2.0 * f * f2 * p;
  return e * kLn2High + (2.0 * f + (tail + e * kLn2Low));
}

// cos(2 pi u) for u in [0, 1]. u is folded, exactly, to b in [0, 1/8] with
// a sign and a choice: cos 2 pi u = +-cos(2 pi b) or +-sin(2 pi b); x =
// 2 pi b <= pi/4 then goes through the Taylor series of cos and of sin to
// x^16 and x^17 (remainders below 3e-18).
inline double Cos2Pi(double u) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // Distance from the nearest whole turn, a in [0, 1/2]: cos 2 pi u = cos 2 pi
  // a.
  const double a_low = u;
  const double a_high = 1.0 - u;
  const double a = u > 0.5 ? a_high : a_low;
  // Past a quarter turn the cosine changes sign: c = min(a, 1/2 - a).
  const bool negate = a > 0.25;
  const double c = negate ? 0.5 - a : a;
  // Past an eighth, cos 2 pi c = sin 2 pi (1/4 - c).
  const bool use_sine = c > 0.125;
  const double b = use_sine ? 0.25 - c : c;
  const double x = kTwoPi * b;
  const double x2 = x * x;
  double cosine = 1.0 / 20922789888000.0;  // 1 / 16!
  cosine = cosine * x2 - 1.0 / 87178291200.0;
  cosine = cosine * x2 + 1.0 / 479001600.0;
  cosine = cosine * x2 - 1.0 / 3628800.0;
  cosine = cosine * x2 + 1.0 / 40320.0;
  cosine = cosine * x2 - 1.0 / 720.0;
  cosine = cosine * x2 + 1.0 / 24.0;
  cosine = cosine * x2 - 0.5;
  cosine = cosine * x2 + 1.0;
  double sine = 1.0 / 355687428096000.0;  // 1 / 17!
  sine = sine * x2 - 1.0 / 1307674368000.0;
  sine = sine * x2 + 1.0 / 6227020800.0;
  sine = sine * x2 - 1.0 / 39916800.0;
  sine = sine * x2 + 1.0 / 362880.0;
  sine = sine * x2 - 1.0 / 5040.0;
  sine = sine * x2 + 1.0 / 120.0;
  sine = sine * x2 - 1.0 / 6.0;
  sine = x + x * (x2 * sine);
  const double magnitude = use_sine ? sine : cosine;
  const double negated = -magnitude;
  return negate ? negated : magnitude;
}

}  // namespace avoidlab::vector_math
