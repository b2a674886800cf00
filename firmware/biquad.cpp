// Biquad cascade runtime and its Tustin design from num(s)/den(s): the JTF filter Q(s) of eq. 26
// of the reference chapter, realised as a discrete cascade through the bilinear (Tustin) map
//   s = c (z - 1) / (z + 1),  c = 2 rate_Hz,  or  c = w_p / tan(w_p / (2 rate_Hz)) (pre-warped).
// Design: validate; factor num and den in the s-plane (companion-matrix eigenvalues in double,
// fixed-size Eigen storage, no heap); group roots into monic first/second-order factors; map each
// section on its own; round to float; put the overall gain in `gain`.
// Conventions:
//  * The cascade gain is applied at the OUTPUT: y = gain * section[n-1](...section[0](x)).
//  * Each section is scaled to unit gain at DC (else at high frequency, else at its resonance) so
//    that signals inside the cascade stay near the input's size.
//  * `gain` is computed from the float coefficients so that the discrete gain at z = 1 equals
//    num(0)/den(0); when num(0) = 0 and the degrees are equal, the gain at z = -1 equals the
//    continuous high-frequency gain num[0]/den[0] instead.
#include "firmware/biquad.hpp"

#include <algorithm>
#include <cmath>

// Eigen's blocked Householder code (instantiated, never run for n <= 8) trips GCC 12's
// -Wmaybe-uninitialized inside Eigen's own headers; silence that for Eigen only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Eigenvalues>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace jtf {
namespace {

using Complex = std::complex<double>;
using CompanionMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFilterOrder, kMaxFilterOrder>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kStabilityMargin = 1e-9;  // a complex pole is stable if Re p < -margin |p|
constexpr int kNewtonPolishSteps = 4;      // per root, after the eigenvalue solve

double d(float v) { return static_cast<double>(v); }
int clamped_count(int count) { return std::clamp(count, 0, kMaxBiquads); }

// Forbids Eigen's heap for its lifetime. The board defines EIGEN_NO_MALLOC (a compile-time
// ban); the host build uses Eigen's runtime switch, since its binaries also link the simulator's
// dynamic matrices (see the top-level CMakeLists.txt).
struct NoHeapScope {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  bool previous = Eigen::internal::is_malloc_allowed();
  NoHeapScope() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoHeapScope() { Eigen::internal::set_is_malloc_allowed(previous); }
  NoHeapScope(const NoHeapScope&) = delete;
  NoHeapScope& operator=(const NoHeapScope&) = delete;
#endif
};

// Roots of a real polynomial: the real ones, and one member of each complex-conjugate pair.
struct Roots {
  double real[kMaxFilterOrder] = {};
  int real_count = 0;
  Complex pair[kMaxBiquads] = {};
  int pair_count = 0;
};

// Monic factor c[0] s^2 + c[1] s + c[2]: order 2 has c[0] = 1; order 1 is {0, 1, -r}; order 0 is 1.
struct Factor {
  double c[3] = {0.0, 0.0, 1.0};
  int order = 0;
};

// coef[0] + coef[1] z^-1 + coef[2] z^-2 and its exact values at z = +1 and z = -1.
struct Discrete {
  double coef[3] = {};
  double at_plus_one = 0.0;
  double at_minus_one = 0.0;
};

// Horner evaluation of c[0] s^(len-1) + ... + c[len-1], and of its derivative.
Complex evaluate(const double* c, int len, Complex s, Complex* derivative = nullptr) {
  Complex value = 0.0, slope = 0.0;
  for (int k = 0; k < len; ++k) {
    slope = slope * s + value;
    value = value * s + c[k];
  }
  if (derivative != nullptr) *derivative = slope;
  return value;
}

// Newton steps on the unscaled polynomial, each kept only if it reduces |p(root)|.
Complex polish(const double* c, int degree, Complex root) {
  for (int step = 0; step < kNewtonPolishSteps; ++step) {
    Complex slope;
    const Complex value = evaluate(c, degree + 1, root, &slope);
    if (value == 0.0 || slope == 0.0) break;
    const Complex next = root - value / slope;
    if (!(std::abs(evaluate(c, degree + 1, next)) < std::abs(value))) break;
    root = next;
  }
  return root;
}

// Roots of c[0] s^n + ... + c[n] (c[0] != 0, c[n] != 0, n <= 8), appended to `roots`. The
// variable is scaled, s = sigma t with |constant term| = 1, to balance the companion matrix.
bool find_roots(const double* c, int degree, Roots& roots) {
  if (degree == 0) return true;
  if (degree == 1) {
    roots.real[roots.real_count++] = -c[1] / c[0];
    return true;
  }
  const double sigma = std::pow(std::abs(c[degree] / c[0]), 1.0 / degree);
  CompanionMatrix companion = CompanionMatrix::Zero(degree, degree);
  double sigma_power = 1.0;
  for (int k = 1; k <= degree; ++k) {
    sigma_power *= sigma;
    companion(0, k - 1) = -c[k] / (c[0] * sigma_power);
    if (k < degree) companion(k, k - 1) = 1.0;
  }
  const NoHeapScope no_heap;  // Eigen asserts (in builds with asserts) if it touches the heap
  Eigen::EigenSolver<CompanionMatrix> solver(degree);  // storage within the fixed maximum size
  solver.compute(companion, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return false;
  const int pairs_before = roots.pair_count;
  int lower_count = 0;
  for (int i = 0; i < degree; ++i) {
    const Complex eigenvalue = solver.eigenvalues()(i) * sigma;
    if (!std::isfinite(eigenvalue.real()) || !std::isfinite(eigenvalue.imag())) return false;
    if (eigenvalue.imag() == 0.0) {  // Eigen gives real eigenvalues an exact zero imaginary part
      roots.real[roots.real_count++] = polish(c, degree, eigenvalue).real();
    } else if (eigenvalue.imag() < 0.0) {
      ++lower_count;
    } else if (roots.pair_count < kMaxBiquads) {
      roots.pair[roots.pair_count++] = polish(c, degree, eigenvalue);
    }
  }
  return lower_count == roots.pair_count - pairs_before;  // every pair seen from both sides
}

// Complex pairs first, then real roots two by two, then a leftover first-order factor (last).
// Real roots are sorted by magnitude; the leftover takes the slowest, and pairs are formed
// outside-in (slowest with fastest). A section's DC denominator 1 + a1 + a2 scales with the
// product of its pole magnitudes while float holds it only to 2^-25 absolute, so this keeps the
// worst-conditioned section as good as the roots allow.
int make_factors(const Roots& roots, Factor* factors) {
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

// Tustin map of one polynomial p of a section of order m: p(c (z-1)/(z+1)) (z+1)^m / z^m, divided
// by `divisor`. Values at z = +-1 follow exactly from (z-1) and (z+1) vanishing there.
Discrete bilinear(const Factor& p, int order, double c, double divisor) {
  const double c2 = p.c[0] * c * c, c1 = p.c[1] * c, c0 = p.c[2];  // s^2, s, 1 terms
  Discrete r = order == 2 ? Discrete{{c2 + c1 + c0, 2.0 * (c0 - c2), c2 - c1 + c0}, 4 * c0, 4 * c2}
                          : Discrete{{c1 + c0, c0 - c1, 0.0}, 2.0 * c0, 2.0 * c1};
  for (double& value : r.coef) value /= divisor;
  r.at_plus_one /= divisor, r.at_minus_one /= divisor;
  return r;
}

// Rounds to float, choosing the last coefficient so that the smaller (worse conditioned) of the
// values at z = +1 and z = -1 stays as exact as float allows: poles or zeros close to z = 1 (slow
// ones at a high rate) would otherwise lose most of their DC accuracy.
void round_to_float(const Discrete& r, int order, float* out) {
  const bool keep_plus = std::abs(r.at_plus_one) <= std::abs(r.at_minus_one);
  const double first = d(out[0] = static_cast<float>(r.coef[0]));
  if (order == 1) {  // b0 + b1 z^-1 (or 1 + a1 z^-1)
    out[1] = static_cast<float>(keep_plus ? r.at_plus_one - first : first - r.at_minus_one);
    out[2] = 0.0f;
  } else {
    const double second = d(out[1] = static_cast<float>(r.coef[1]));
    out[2] = static_cast<float>(keep_plus ? r.at_plus_one - first - second
                                          : r.at_minus_one - first + second);
  }
}

// Gain of a float section at z = +1 (sign = 1) or z = -1 (sign = -1), computed in double.
double section_gain_at(const Biquad& q, double sign) {
  return (d(q.b0) + sign * d(q.b1) + d(q.b2)) / (1.0 + sign * d(q.a1) + d(q.a2));
}

}  // namespace

float biquad_cascade_step(const BiquadCascade& filter, BiquadState& state, float x) {
  float signal = x;
  for (int i = 0; i < clamped_count(filter.count); ++i) {  // transposed direct form II
    const Biquad& q = filter.section[i];
    const float y = q.b0 * signal + state.s1[i];
    state.s1[i] = q.b1 * signal - q.a1 * y + state.s2[i];
    state.s2[i] = q.b2 * signal - q.a2 * y;
    signal = y;
  }
  return filter.gain * signal;  // gain at the output
}

void biquad_cascade_settle(const BiquadCascade& filter, BiquadState& state, float x) {
  double input = d(x);  // the sections see x itself: the gain is applied at the output
  for (int i = 0; i < clamped_count(filter.count); ++i) {  // fixed point for a constant input
    const Biquad& q = filter.section[i];
    const double output = section_gain_at(q, 1.0) * input;
    const double s2 = d(q.b2) * input - d(q.a2) * output;
    state.s2[i] = static_cast<float>(s2);
    state.s1[i] = static_cast<float>(d(q.b1) * input - d(q.a1) * output + s2);
    input = output;
  }
}

std::complex<double> biquad_cascade_response(const BiquadCascade& filter, double w_rad_s,
                                             double rate_Hz) {
  const Complex z1 = std::exp(Complex(0.0, -w_rad_s / rate_Hz));  // z^-1
  Complex response = d(filter.gain);
  for (int i = 0; i < clamped_count(filter.count); ++i) {
    const Biquad& q = filter.section[i];
    response *= (d(q.b0) + z1 * (d(q.b1) + z1 * d(q.b2))) / (1.0 + z1 * (d(q.a1) + z1 * d(q.a2)));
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
  return evaluate(tf.num, std::clamp(tf.num_len, 0, top), s) /
         evaluate(tf.den, std::clamp(tf.den_len, 0, top), s);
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
  for (; num_first < tf.num_len && tf.num[num_first] == 0.0; ++num_first) {}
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
  Roots poles;
  if (!find_roots(den, den_degree, poles)) return E::kRootFindingFailed;
  for (int i = 0; i < poles.real_count; ++i) if (!(poles.real[i] < 0.0)) return E::kUnstable;
  for (int i = 0; i < poles.pair_count; ++i) {
    if (!(poles.pair[i].real() < -kStabilityMargin * std::abs(poles.pair[i]))) return E::kUnstable;
  }
  if (num_len == 0) {  // Q = 0: count 0, gain 0
    out = BiquadCascade{};
    return E::kOk;
  }

  // Zeros: those at s = 0 exactly (trailing zero coefficients), then the others.
  int num_degree = num_len - 1;
  Roots zeros;
  for (; num_degree > 0 && num[num_degree] == 0.0; --num_degree) {
    zeros.real[zeros.real_count++] = 0.0;
  }
  if (!find_roots(num, num_degree, zeros)) return E::kRootFindingFailed;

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

  // Tustin map of every section (a0 = 1), then rounding to float.
  const double c = prewarp_rad_s > 0.0 ? prewarp_rad_s / std::tan(prewarp_rad_s / (2.0 * rate_Hz))
                                       : 2.0 * rate_Hz;
  const double leading_ratio = num[0] / den[0];
  double gain = leading_ratio;
  BiquadCascade result;
  result.count = count;
  for (int i = 0; i < count; ++i) {
    const int order = den_factors[i].order;
    const double scale = section_scale(section_num[i], den_factors[i]);
    const double a0 = bilinear(den_factors[i], order, c, 1.0).coef[0];
    float a[3], b[3];
    round_to_float(bilinear(den_factors[i], order, c, a0), order, a);
    round_to_float(bilinear(section_num[i], order, c, a0 / scale), order, b);
    result.section[i] = {b[0], b[1], b[2], a[1], a[2]};
    gain /= scale;
  }

  // Re-normalise on the float coefficients at z = 1 (DC) or, failing that, z = -1 (s -> inf).
  const bool dc_defined = num[num_len - 1] != 0.0;
  if (dc_defined || num_len - 1 == den_degree) {
    const double z = dc_defined ? 1.0 : -1.0;
    gain = dc_defined ? num[num_len - 1] / den[den_degree] : leading_ratio;
    for (int i = 0; i < count; ++i) gain /= section_gain_at(result.section[i], z);
  }
  result.gain = static_cast<float>(gain);
  bool finite = std::isfinite(result.gain);  // false e.g. for a gain beyond the float range
  for (const Biquad& q : result.section) {
    for (float v : {q.b0, q.b1, q.b2, q.a1, q.a2}) finite = finite && std::isfinite(v);
  }
  if (!finite) return E::kNotFinite;
  out = result;
  return E::kOk;
}

}  // namespace jtf
