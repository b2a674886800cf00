// Biquad cascade runtime and its Tustin design from num(s)/den(s): the JTF filter Q(s) of eq. 26
// of the reference chapter, realised as a discrete cascade through the bilinear (Tustin) map
//   s = c (z - 1) / (z + 1) = c d / (2 + d),  d = z - 1,
//   c = 2 rate_Hz,  or  c = w_p / tan(w_p / (2 rate_Hz)) (pre-warped).
// Design: validate; factor num and den in the s-plane (polynomial_roots.hpp: double, no heap);
// group roots into monic first/second-order factors; map each section on its own straight into
// delta form (biquad.hpp) in double; round to float; put the overall gain in `gain`. Conventions:
//  * The cascade gain is applied at the OUTPUT: y = gain * section[n-1](...section[0](x)).
//  * Each section is scaled to unit gain at DC (else at high frequency, else at its resonance) so
//    that signals inside the cascade stay near the input's size.
//  * `gain` is computed from the float coefficients so that the discrete gain at z = 1 equals
//    num(0)/den(0); when num(0) = 0 and the degrees are equal, the gain at z = -1 equals the
//    continuous high-frequency gain num[0]/den[0] instead.
#include "firmware/biquad.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"
#include "firmware/polynomial_roots.hpp"

namespace jtf {
namespace {

using Complex = std::complex<double>;
constexpr double kStabilityMargin = 1e-9;  // a complex pole is stable if Re p < -margin |p|

double d(float v) { return static_cast<double>(v); }
int clamped_count(int count) { return std::clamp(count, 0, kMaxBiquads); }

// Monic factor c[0] s^2 + c[1] s + c[2]: order 2 has c[0] = 1; order 1 is {0, 1, -r}; order 0 is 1.
struct Factor {
  double c[3] = {0.0, 0.0, 1.0};
  int order = 0;
};

// Complex pairs first, then real roots two by two, then a leftover first-order factor (last).
// Real roots are sorted by magnitude; the leftover takes the slowest, and pairs are formed
// outside-in (slowest with fastest). (This pairing was chosen for the z form, whose DC
// denominator 1 + a1 + a2 float held only to 2^-25 absolute; the delta form holds A2 to full
// relative precision whatever the pairing, and the order is kept so the sections do not move.)
int make_factors(const PolynomialRoots& roots, Factor* factors) {
  int count = 0;
  for (int i = 0; i < roots.pair_count; ++i) {
    factors[count++] = {{1.0, -2.0 * roots.pair[i].real(), std::norm(roots.pair[i])}, 2};
  }
  double sorted[kMaxFilterOrder] = {};
  const int n = roots.real_count;
  for (int i = 0; i < n; ++i) {  // insertion sort, at most 8 x 8 steps
    int j = i;
    for (; j > 0 && std::abs(sorted[j - 1]) > std::abs(roots.real[i]); --j) {
      sorted[j] = sorted[j - 1];
    }
    sorted[j] = roots.real[i];
  }
  const int first = n % 2;  // sorted[0] is the leftover when n is odd
  for (int i = 0; i < (n - first) / 2; ++i) {
    const double r0 = sorted[first + i], r1 = sorted[n - 1 - i];
    factors[count++] = {{1.0, -(r0 + r1), r0 * r1}, 2};
  }
  if (first == 1) factors[count++] = {{0.0, 1.0, -sorted[0]}, 1};
  return count;
}

// Scale giving the monic section num/den unit gain at DC; if num(0) = 0, unit gain at high
// frequency (equal orders); otherwise (num = s over a quadratic) unit gain at the resonance.
double section_scale(const Factor& num, const Factor& den) {
  if (num.c[2] != 0.0) return den.c[2] / num.c[2];
  return num.order == den.order ? 1.0 : den.c[1];
}

// Tustin map of one polynomial p of a section of order m into delta form:
//   p(c d / (2 + d)) (2 + d)^m / d^m = coef[0] + coef[1] d^-1 + coef[2] d^-2,
// divided by `divisor`. With p = c[0] s^2 + c[1] s + c[2], C2 = c[0] c^2, C1 = c[1] c, C0 = c[2]:
//   m = 2: {C2 + C1 + C0, 2 C1 + 4 C0, 4 C0};   m = 1 (c[0] = 0): {C1 + C0, 2 C0, 0}.
// These are the z-form sums (b0, 2 b0 + b1, b0 + b1 + b2) written out, so for a stable factor
// (all c[k] of one sign) no cancellation occurs: the small coefficients keep full relative
// precision in double, instead of being differences of numbers near 2 and 1.
struct DeltaPoly {
  double coef[3] = {};
};

DeltaPoly tustin_delta(const Factor& p, int order, double c, double divisor) {
  const double c2 = p.c[0] * c * c, c1 = p.c[1] * c, c0 = p.c[2];  // s^2, s, 1 terms
  DeltaPoly r = order == 2 ? DeltaPoly{{c2 + c1 + c0, 2.0 * c1 + 4.0 * c0, 4.0 * c0}}
                           : DeltaPoly{{c1 + c0, 2.0 * c0, 0.0}};
  for (double& value : r.coef) value /= divisor;
  return r;
}

bool is_first_order(const Biquad& q) { return q.A2 == 0.0f && q.B2 == 0.0f; }

// Gain of a float section at DC (z = 1, d = 0) or at z = -1 (d = -2), computed in double:
//   DC: B2 / A2 (second order), B1 / A1 (first order);
//   z = -1: (4 b0 - 2 B1 + B2) / (4 - 2 A1 + A2), resp. (2 b0 - B1) / (2 - A1).
double section_gain_at_dc(const Biquad& q) {
  return is_first_order(q) ? d(q.B1) / d(q.A1) : d(q.B2) / d(q.A2);
}

double section_gain_at_nyquist(const Biquad& q) {
  return is_first_order(q)
             ? (2.0 * d(q.b0) - d(q.B1)) / (2.0 - d(q.A1))
             : (4.0 * d(q.b0) - 2.0 * d(q.B1) + d(q.B2)) / (4.0 - 2.0 * d(q.A1) + d(q.A2));
}

}  // namespace

Biquad biquad_from_z(double b0, double b1, double b2, double a1, double a2) {
  const auto f = [](double v) { return static_cast<float>(v); };
  if (b2 == 0.0 && a2 == 0.0) return {f(b0), f(b0 + b1), 0.0f, f(1.0 + a1), 0.0f};
  return {f(b0), f(2.0 * b0 + b1), f(b0 + b1 + b2), f(2.0 + a1), f(1.0 + a1 + a2)};
}

// Stability in delta form. Second order: the poles of z^2 + a1 z + a2 are strictly inside the
// unit circle iff (Jury's triangle) 1 + a1 + a2 > 0, 1 - a1 + a2 > 0 and a2 < 1 (a2 > -1 then
// follows from the sum of the first two). With a1 = A1 - 2, a2 = A2 - A1 + 1:
//   1 + a1 + a2 = A2            > 0,
//   1 - a1 + a2 = 4 - 2 A1 + A2 > 0,   i.e.  2 A1 - 4 < A2,
//   1 - a2      = A1 - A2       > 0,   i.e.  A1 > A2,
// so the stable region is 0 < A2 < A1 < 2 + A2 / 2 (which implies A1 > 0). First order
// (A2 = B2 = 0; the accumulator s2 is then never driven and stays 0): the pole z = 1 - A1 is
// inside iff 0 < A1 < 2. A2 = 0 with B2 != 0 is a true pole at z = 1 (an integrator): unstable.
// Evaluated in double on the float values: 2 A1 - 4 is exact for 2^-26 <= A1 < 2^50 (a stable
// section has A1 < 4), and below 2^-26 it is ~ -4 < A2, decided correctly anyway. NaN fails
// every comparison.
bool biquad_is_stable(const Biquad& q) {
  const double A1 = d(q.A1), A2 = d(q.A2);
  if (is_first_order(q)) return A1 > 0.0 && A1 < 2.0;
  return A2 > 0.0 && A1 > A2 && 2.0 * A1 - 4.0 < A2;
}

void biquad_cascade_settle(const BiquadCascade& filter, BiquadState& state, float x) {
  double input = d(x);  // the sections see x itself: the gain is applied at the output
  for (int i = 0; i < clamped_count(filter.count); ++i) {  // fixed point for a constant input
    const Biquad& q = filter.section[i];
    // Constant y: the s2 update gives B2 x = A2 y (first order: s2 = 0), the s1 update
    // s2 = A1 y - B1 x, and the output s1 = y - b0 x.
    const double output = section_gain_at_dc(q) * input;
    // Each accumulator is the double fixed point rounded to float, its carry the rounding.
    const double s1 = output - d(q.b0) * input;
    const double s2 = is_first_order(q) ? 0.0 : d(q.A1) * output - d(q.B1) * input;
    state.s1[i] = static_cast<float>(s1);
    state.c1[i] = static_cast<float>(s1 - d(state.s1[i]));
    state.s2[i] = static_cast<float>(s2);
    state.c2[i] = static_cast<float>(s2 - d(state.s2[i]));
    input = output;
  }
}

// Evaluated in delta form with d = z - 1 = exp(j w T) - 1 = 2 j sin(w T / 2) exp(j w T / 2),
// which keeps full relative precision as w T -> 0. (Converting back to the z form, even in
// double, would recover 1 + a1 + a2 = A2 only to ~ 2^-53 / A2 relative: 1e-6 for the slowest
// sections at 10 kHz.) The transfer function evaluated is the same.
std::complex<double> biquad_cascade_response(const BiquadCascade& filter, double w_rad_s,
                                             double rate_Hz) {
  const double half = 0.5 * w_rad_s / rate_Hz;
  const Complex delta = 2.0 * std::sin(half) * Complex(-std::sin(half), std::cos(half));
  Complex response = d(filter.gain);
  for (int i = 0; i < clamped_count(filter.count); ++i) {
    const Biquad& q = filter.section[i];
    // (b0 d^2 + B1 d + B2) / (d^2 + A1 d + A2), first order (b0 d + B1) / (d + A1).
    response *= is_first_order(q) ? (d(q.b0) * delta + d(q.B1)) / (delta + d(q.A1))
                                  : ((d(q.b0) * delta + d(q.B1)) * delta + d(q.B2)) /
                                        ((delta + d(q.A1)) * delta + d(q.A2));
  }
  return response;
}

bool make_continuous_tf(const double* num, int num_len, const double* den, int den_len,
                        ContinuousTf& out) {
  const auto fits = [](const double* p, int len) {
    return len >= 0 && len <= kMaxFilterOrder + 1 && (len == 0 || p != nullptr);
  };
  if (!fits(num, num_len) || !fits(den, den_len)) return false;
  out = ContinuousTf{};
  std::copy(num, num + num_len, out.num);
  std::copy(den, den + den_len, out.den);
  out.num_len = num_len, out.den_len = den_len;
  return true;
}

std::complex<double> continuous_response(const ContinuousTf& tf, std::complex<double> s) {
  const int top = kMaxFilterOrder + 1;
  return evaluate_polynomial(tf.num, std::clamp(tf.num_len, 0, top), s) /
         evaluate_polynomial(tf.den, std::clamp(tf.den_len, 0, top), s);
}

const char* to_string(FilterDesignError error) {
  using E = FilterDesignError;
  switch (error) {
    case E::kOk: return "ok";
    case E::kEmpty: return "numerator or denominator has no coefficient";
    case E::kNotFinite: return "a coefficient or a designed value is NaN or infinite";
    case E::kLeadingZero: return "denominator's leading coefficient is zero";
    case E::kImproper: return "numerator degree exceeds denominator degree (improper)";
    case E::kTooHighOrder: return "filter order above 8";
    case E::kUnstable:
      return "denominator has a pole with non-negative real part (Q must be stable)";
    case E::kBadRate: return "sample rate is not finite and positive";
    case E::kBadPrewarp: return "pre-warp frequency is negative, not finite, or at/above Nyquist";
    case E::kRootFindingFailed: return "polynomial root finding did not converge";
  }
  return "unknown filter design error";
}

FilterDesignError tustin_design(const ContinuousTf& tf, double rate_Hz, double prewarp_rad_s,
                                BiquadCascade& out) {
  using E = FilterDesignError;
  if (tf.num_len <= 0 || tf.den_len <= 0) return E::kEmpty;
  if (tf.num_len > kMaxFilterOrder + 1 || tf.den_len > kMaxFilterOrder + 1) return E::kTooHighOrder;
  if (!std::all_of(tf.num, tf.num + tf.num_len, [](double v) { return std::isfinite(v); }) ||
      !std::all_of(tf.den, tf.den + tf.den_len, [](double v) { return std::isfinite(v); })) {
    return E::kNotFinite;
  }
  if (!std::isfinite(rate_Hz) || !(rate_Hz > 0.0)) return E::kBadRate;
  if (!std::isfinite(prewarp_rad_s) || prewarp_rad_s < 0.0 || prewarp_rad_s >= kPi * rate_Hz) {
    return E::kBadPrewarp;
  }
  int num_first = 0;  // strip the numerator's leading zeros
  for (; num_first < tf.num_len && tf.num[num_first] == 0.0; ++num_first) {
  }
  const double* num = tf.num + num_first;
  const int num_len = tf.num_len - num_first;  // 0: identically zero numerator (Q = 0)
  const double* den = tf.den;
  const int den_degree = tf.den_len - 1;
  if (den[0] == 0.0) return E::kLeadingZero;
  if (num_len - 1 > den_degree) return E::kImproper;

  // Poles. Hurwitz's necessary condition (all coefficients nonzero and of one sign) rejects poles
  // at s = 0 and purely imaginary pairs exactly; the roots then give the general test.
  for (int k = 1; k <= den_degree; ++k) {
    if (den[k] == 0.0 || std::signbit(den[k]) != std::signbit(den[0])) return E::kUnstable;
  }
  PolynomialRoots poles;
  if (!find_polynomial_roots(den, den_degree, poles)) return E::kRootFindingFailed;
  for (int i = 0; i < poles.real_count; ++i)
    if (!(poles.real[i] < 0.0)) return E::kUnstable;
  for (int i = 0; i < poles.pair_count; ++i) {
    if (!(poles.pair[i].real() < -kStabilityMargin * std::sqrt(std::norm(poles.pair[i]))))
      return E::kUnstable;
  }
  if (num_len == 0) {  // Q = 0: count 0, gain 0
    out = BiquadCascade{};
    return E::kOk;
  }

  // Zeros: those at s = 0 exactly (trailing zero coefficients), then the others.
  int num_degree = num_len - 1;
  PolynomialRoots zeros;
  for (; num_degree > 0 && num[num_degree] == 0.0; --num_degree) {
    zeros.real[zeros.real_count++] = 0.0;
  }
  if (!find_polynomial_roots(num, num_degree, zeros)) return E::kRootFindingFailed;

  // One section per denominator factor. Numerator factors go to the quadratic sections in order,
  // a first-order one to the first-order section if there is one; the rest get numerator 1.
  Factor den_factors[kMaxBiquads], num_factors[kMaxBiquads], section_num[kMaxBiquads];
  const int count = make_factors(poles, den_factors);
  const int num_count = make_factors(zeros, num_factors);
  for (int k = 0, next = 0; k < num_count; ++k) {
    const bool to_last =
        count > 0 && num_factors[k].order == 1 && den_factors[count - 1].order == 1;
    const int target = to_last ? count - 1 : next++;
    if (target >= count || num_factors[k].order > den_factors[target].order) {
      return E::kRootFindingFailed;  // cannot happen for a proper tf; kept as a guard
    }
    section_num[target] = num_factors[k];
  }

  // Tustin map of every section straight into delta form (leading den coefficient 1), then
  // rounding to float: each small coefficient keeps its relative precision.
  const double c = prewarp_rad_s > 0.0 ? prewarp_rad_s / std::tan(prewarp_rad_s / (2.0 * rate_Hz))
                                       : 2.0 * rate_Hz;
  const double leading_ratio = num[0] / den[0];
  double gain = leading_ratio;
  BiquadCascade result;
  result.count = count;
  for (int i = 0; i < count; ++i) {
    const int order = den_factors[i].order;
    const double scale = section_scale(section_num[i], den_factors[i]);
    const double a0 = tustin_delta(den_factors[i], order, c, 1.0).coef[0];
    const DeltaPoly a = tustin_delta(den_factors[i], order, c, a0);
    const DeltaPoly b = tustin_delta(section_num[i], order, c, a0 / scale);
    const auto f = [](double v) { return static_cast<float>(v); };
    result.section[i] = {f(b.coef[0]), f(b.coef[1]), f(b.coef[2]), f(a.coef[1]), f(a.coef[2])};
    gain /= scale;
  }

  // Re-normalise on the float coefficients at z = 1 (DC) or, failing that, z = -1 (s -> inf).
  const bool dc_defined = num[num_len - 1] != 0.0;
  if (dc_defined || num_len - 1 == den_degree) {
    gain = dc_defined ? num[num_len - 1] / den[den_degree] : leading_ratio;
    for (int i = 0; i < count; ++i) {
      gain /= dc_defined ? section_gain_at_dc(result.section[i])
                         : section_gain_at_nyquist(result.section[i]);
    }
  }
  result.gain = static_cast<float>(gain);
  bool finite = std::isfinite(result.gain);  // false e.g. for a gain beyond the float range
  for (const Biquad& q : result.section) {
    for (float v : {q.b0, q.B1, q.B2, q.A1, q.A2}) finite = finite && std::isfinite(v);
  }
  if (!finite) return E::kNotFinite;
  out = result;
  return E::kOk;
}

}  // namespace jtf
