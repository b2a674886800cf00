// Roots of a real polynomial of degree <= 8, for the Tustin design of Q(s) (biquad.cpp).
// Plain double arithmetic only (no heap, no libm beyond sqrt, ldexp and frexp, which are exact
// or correctly rounded everywhere), so the board and the host find the same roots bit for bit.
#pragma once
#include <complex>

#include "firmware/biquad.hpp"

namespace jtf {

// The real roots, and one member (Im > 0) of each complex-conjugate pair.
struct PolynomialRoots {
  double real[kMaxFilterOrder] = {};
  int real_count = 0;
  std::complex<double> pair[kMaxBiquads] = {};
  int pair_count = 0;
};

// Horner evaluation of c[0] s^(len-1) + ... + c[len-1], and of its derivative if asked.
std::complex<double> evaluate_polynomial(const double* c, int len, std::complex<double> s,
                                         std::complex<double>* derivative = nullptr);

// Roots of c[0] s^n + ... + c[n] (c[0] != 0, c[n] != 0, 0 <= n <= kMaxFilterOrder), appended to
// `roots`. False when the iteration does not settle or the roots do not come in conjugate pairs
// (nothing useful is appended then).
bool find_polynomial_roots(const double* c, int degree, PolynomialRoots& roots);

}  // namespace jtf
