// sin and cos computed by the project itself, from + - * / only, so that the board (newlib) and
// the host (glibc) get the same bits: the two C libraries' sin and cos differ by up to an ulp.
// Used where host and board must agree exactly (the processor-in-the-loop plant's gravity term).
// Accuracy: within ~2 ulps of the true value for |x| < 1e5 (Cody-Waite reduction by pi/2 with a
// three-part constant, then Taylor polynomials on [-pi/4, pi/4] to degree 17 / 16, whose
// truncation is below 2^-60); beyond that the reduction loses accuracy (not used there).
#pragma once
#include <cstdint>

namespace jtf::portable {

namespace detail {

// pi/2 in three parts (the first two of 33 significant bits, so k * part is exact for
// |k| < 2^20; their sum is pi/2 within 1e-37).
inline constexpr double kHalfPi1 = 0x1.921fb54400000p+0;    // 33 bits
inline constexpr double kHalfPi2 = 0x1.0b4611a600000p-34;   // the next 33 bits
inline constexpr double kHalfPi3 = 0x1.3198a2e037073p-69;   // the rest, rounded
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;  // 2/pi

// sin(r) and cos(r) for |r| <= pi/4: Horner form of the Taylor series.
inline double sin_kernel(double r) {
  const double r2 = r * r;
  double p = 1.0 / 355687428096000.0;  // 1/17!
  p = p * r2 - 1.0 / 1307674368000.0;  // 1/15!
  p = p * r2 + 1.0 / 6227020800.0;     // 1/13!
  p = p * r2 - 1.0 / 39916800.0;       // 1/11!
  p = p * r2 + 1.0 / 362880.0;         // 1/9!
  p = p * r2 - 1.0 / 5040.0;           // 1/7!
  p = p * r2 + 1.0 / 120.0;            // 1/5!
  p = p * r2 - 1.0 / 6.0;              // 1/3!
  return r + r * (r2 * p);
}
inline double cos_kernel(double r) {
  const double r2 = r * r;
  double p = 1.0 / 20922789888000.0;  // 1/16!
  p = p * r2 - 1.0 / 87178291200.0;   // 1/14!
  p = p * r2 + 1.0 / 479001600.0;     // 1/12!
  p = p * r2 - 1.0 / 3628800.0;       // 1/10!
  p = p * r2 + 1.0 / 40320.0;         // 1/8!
  p = p * r2 - 1.0 / 720.0;           // 1/6!
  p = p * r2 + 1.0 / 24.0;            // 1/4!
  p = p * r2 - 0.5;                   // 1/2!
  return 1.0 + r2 * p;
}

// x = k pi/2 + r, |r| <= ~pi/4; returns r and k mod 4.
inline double reduce(double x, int& quadrant) {
  const double k = static_cast<double>(static_cast<std::int64_t>(
      x * kTwoOverPi + (x >= 0.0 ? 0.5 : -0.5)));  // nearest integer, ties away from zero
  quadrant = static_cast<int>(static_cast<std::int64_t>(k) & 3);
  return ((x - k * kHalfPi1) - k * kHalfPi2) - k * kHalfPi3;
}

}  // namespace detail

inline double sin(double x) {
  int quadrant = 0;
  const double r = detail::reduce(x, quadrant);
  switch (quadrant) {
    case 0: return detail::sin_kernel(r);
    case 1: return detail::cos_kernel(r);
    case 2: return -detail::sin_kernel(r);
    default: return -detail::cos_kernel(r);
  }
}

inline double cos(double x) {
  int quadrant = 0;
  const double r = detail::reduce(x, quadrant);
  switch (quadrant) {
    case 0: return detail::cos_kernel(r);
    case 1: return -detail::sin_kernel(r);
    case 2: return -detail::cos_kernel(r);
    default: return detail::sin_kernel(r);
  }
}

}  // namespace jtf::portable
