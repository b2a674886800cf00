// Tests of the biquad cascade and its Tustin design (the JTF filter Q(s) of eq. 26).
//
// Tolerances come from two error sources, each bounded from theory:
//  * Tustin frequency warping: the discrete response at w equals the continuous one at
//    w_a = c tan(w T / 2) (c = 2/T), i.e. w_a = w (1 + (w T)^2 / 12 + ...). The relative error
//    against H(jw) is therefore about |d ln H / d ln w| * (w T)^2 / 12 (bound used: 1.5 times
//    that, the factor covering the next term of the series).
//  * Float coefficients. The sections are in delta form (firmware/biquad.hpp),
//      H_i = N_i / D_i = (b0 d^2 + B1 d + B2) / (d^2 + A1 d + A2),  d = z - 1
//    (first order: (b0 d + B1) / (d + A1)), each coefficient computed in double and rounded to
//    float with relative error <= u = 2^-24. To first order a relative change e_k of one
//    coefficient moves ln H_i by e_k * term_k / N_i (numerator) or -e_k * term_k / D_i, so
//      |d ln H_i(d)| <= u * cond_i(d),
//      cond_i(d) = (|b0 d^2| + |B1 d| + |B2|) / |N_i(d)| + (|A1 d| + |A2|) / |D_i(d)|.
//    The overall gain is re-normalised on the float coefficients at DC (d = 0; or at z = -1,
//    d = -2, for a zero at DC) and rounded once more, so against the exact Tustin image
//      relative error <= u * (1 + sum_i [cond_i(d) + cond_i(d_ref)]);
//    float_bound() evaluates this (x 1.01 for the second-order terms) plus 1e-9 for the double
//    design itself (roots, evaluation; measured below 1e-12). Unlike the old z form (float a1, a2
//    could hold the DC denominator 1 + a1 + a2 ~ (w T)^2 only to 2^-25 absolute), cond_i stays
//    O(1 / zeta) for poles near z = 1, so slow poles at 10 kHz are now as exact as fast ones.
//  * The runtime recursion (float states, accumulators s += increment). Plain float
//    accumulators have a dead band for a constant input: s stops moving once its increment is
//    below half its ulp (uncompensated_dead_band() below, for the old runtime). The runtime's
//    accumulators are compensated (Kahan), so what remains is the rounding of each sample's
//    increments and output: see compensated_bound().
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "common/constants.hpp"
#include "firmware/biquad.hpp"

namespace jtf {
namespace {

using Complex = std::complex<double>;
using Poly = std::vector<double>;

using jtf::kPi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ContinuousTf make_tf(const Poly& num, const Poly& den) {
  ContinuousTf tf;
  EXPECT_TRUE(make_continuous_tf(num.data(), static_cast<int>(num.size()), den.data(),
                                 static_cast<int>(den.size()), tf));
  return tf;
}

Poly multiply(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

double relative_error(Complex actual, Complex expected) {
  return std::abs(actual - expected) / std::abs(expected);
}

// The exact image of the continuous response under the Tustin map: H(s) at
// s = c (z - 1)/(z + 1) with z = exp(j w T), i.e. s = j c tan(w T / 2).
Complex tustin_image(const ContinuousTf& tf, double w, double rate_Hz, double prewarp = 0.0) {
  const double c = prewarp > 0.0 ? prewarp / std::tan(prewarp / (2.0 * rate_Hz)) : 2.0 * rate_Hz;
  return continuous_response(tf, Complex(0.0, c * std::tan(w / (2.0 * rate_Hz))));
}

// |d ln H / d ln w| of the continuous response, by a central difference.
double log_slope(const ContinuousTf& tf, double w) {
  const double h = 1e-4 * w;
  const Complex up = continuous_response(tf, Complex(0.0, w + h));
  const Complex down = continuous_response(tf, Complex(0.0, w - h));
  return std::abs((up - down) / (2.0 * h)) * w / std::abs(continuous_response(tf, Complex(0.0, w)));
}

// Warping bound described at the top of the file.
double warping_bound(const ContinuousTf& tf, double w, double rate_Hz) {
  const double wT = w / rate_Hz;
  return 1.5 * log_slope(tf, w) * wT * wT / 12.0;
}

constexpr double kU = 0x1p-24;  // float unit round-off

double dbl(float v) { return static_cast<double>(v); }

// d = z - 1 at z = exp(j w T) = 2 j sin(w T / 2) exp(j w T / 2): exact relative precision.
Complex delta_at(double w, double rate_Hz) {
  const double half = 0.5 * w / rate_Hz;
  return 2.0 * std::sin(half) * Complex(-std::sin(half), std::cos(half));
}

bool first_order(const Biquad& b) { return b.A2 == 0.0f && b.B2 == 0.0f; }

// cond_i(d) of the file header.
double condition(const Biquad& b, Complex d) {
  const double m = std::abs(d);
  if (first_order(b)) {
    const Complex n = dbl(b.b0) * d + dbl(b.B1);
    return (std::abs(dbl(b.b0)) * m + std::abs(dbl(b.B1))) / std::abs(n) +
           std::abs(dbl(b.A1)) * m / std::abs(d + dbl(b.A1));
  }
  const Complex n = (dbl(b.b0) * d + dbl(b.B1)) * d + dbl(b.B2);
  const Complex den = (d + dbl(b.A1)) * d + dbl(b.A2);
  const double n_terms =
      std::abs(dbl(b.b0)) * m * m + std::abs(dbl(b.B1)) * m + std::abs(dbl(b.B2));
  return n_terms / std::abs(n) + (std::abs(dbl(b.A1)) * m + std::abs(dbl(b.A2))) / std::abs(den);
}

// Where tustin_design re-normalised the gain: DC when num(0) != 0, else z = -1 when the degrees
// are equal, else nowhere.
enum class Normalised { kAtDc, kAtNyquist, kNowhere };

// Float-coefficient bound against the exact Tustin image (file header).
double float_bound(const BiquadCascade& q, double w, double rate_Hz,
                   Normalised at = Normalised::kAtDc) {
  double sum = 1.0;  // the gain's own rounding
  for (int i = 0; i < q.count; ++i) {
    sum += condition(q.section[i], delta_at(w, rate_Hz));
    if (at == Normalised::kAtDc) sum += condition(q.section[i], 0.0);
    if (at == Normalised::kAtNyquist) sum += condition(q.section[i], -2.0);
  }
  return 1.01 * kU * sum + 1e-9;
}

// Bound on the relative output error, for a constant input x, of the runtime once its
// transient has decayed (evaluated on the state at the end of a long run). The compensated
// accumulators (s + c) integrate each sample's float increment exactly up to the carry's own
// rounding, so what remains per section i (input x_i, output y_i) are the roundings of one
// sample, each <= u of the terms summed:
//  * the increment that fixes the DC output: B2 x_i - A2 y_i (first order: B1 x_i - A1 y_i),
//    whose error e moves the fixed point by e / A2 (resp. e / A1): 2 u (|B2 x_i| + |A2 y_i|) / A2;
//  * the other increment's (B1 x_i - A1 y_i + s2 + c2) rounding, which has zero DC gain to y but
//    jitters it through d / (d^2 + A1 d + A2), at most 1 / A1: u (|B1 x_i| + |A1 y_i| + 2 |s2|) /
//    A1;
//  * the output y = b0 x_i + s1 + c1 itself: u (|b0 x_i| + |s1| + |y_i|).
// The relative errors add along the cascade (each y_i is the next input), plus the gain's rounding
// and the output product: 2 u. The factor 1.5 covers the l1 norm of a section's response over its
// DC gain (the reference sections are well damped) and second-order terms.
double compensated_bound(const BiquadCascade& q, const BiquadState& state, float x) {
  double bound = 2.0 * kU;
  float input = x;
  for (int i = 0; i < q.count; ++i) {
    const Biquad& b = q.section[i];
    const float y = b.b0 * input + state.s1[i] + state.c1[i];
    const double in = std::abs(dbl(input)), out = std::abs(dbl(y));
    double terms = std::abs(dbl(b.b0)) * in + std::abs(dbl(state.s1[i])) + out;
    if (first_order(b)) {
      terms += 2.0 * (std::abs(dbl(b.B1)) * in + dbl(b.A1) * out) / dbl(b.A1);
    } else {
      terms += 2.0 * (std::abs(dbl(b.B2)) * in + dbl(b.A2) * out) / dbl(b.A2);
      terms += (std::abs(dbl(b.B1)) * in + dbl(b.A1) * out + 2.0 * std::abs(dbl(state.s2[i]))) /
               dbl(b.A1);
    }
    bound += kU * terms / out;
    input = y;
  }
  return 1.5 * bound;
}

// The runtime before compensated accumulation (plain float accumulators), kept here to show
// what compensation buys: a slow section froze ~ u A1 / A2 off its fixed point.
float uncompensated_step(const BiquadCascade& filter, BiquadState& state, float x) {
  float signal = x;
  for (int i = 0; i < filter.count; ++i) {
    const Biquad& q = filter.section[i];
    const float y = q.b0 * signal + state.s1[i];
    state.s1[i] += q.B1 * signal - q.A1 * y + state.s2[i];
    state.s2[i] += q.B2 * signal - q.A2 * y;
    signal = y;
  }
  return filter.gain * signal;
}

// Steps `samples` times from rest, then returns the largest relative distance of the output
// from `expected` over the next `window` samples; `bound` gets compensated_bound()'s largest
// value over the window.
double settled_error(const BiquadCascade& q, float x, double expected, int samples, int window,
                     double& bound) {
  BiquadState state;
  for (int k = 0; k < samples; ++k) biquad_cascade_step(q, state, x);
  double worst = 0.0;
  bound = 0.0;
  for (int k = 0; k < window; ++k) {
    bound = std::max(bound, compensated_bound(q, state, x));
    const double y = dbl(biquad_cascade_step(q, state, x));
    worst = std::max(worst, std::abs(y - expected) / std::abs(expected));
  }
  return worst;
}

bool same(const BiquadCascade& a, const BiquadCascade& b) {
  if (a.count != b.count || std::memcmp(&a.gain, &b.gain, sizeof(float)) != 0) return false;
  return std::memcmp(a.section, b.section, sizeof(a.section)) == 0;
}

BiquadCascade design_ok(const ContinuousTf& tf, double rate_Hz, double prewarp = 0.0) {
  BiquadCascade q;
  const FilterDesignError error = tustin_design(tf, rate_Hz, prewarp, q);
  EXPECT_EQ(error, FilterDesignError::kOk) << to_string(error);
  return q;
}

// 8th-order Butterworth low-pass, cut-off wc: four sections s^2 + 2 sin(theta_k) wc s + wc^2.
ContinuousTf butterworth8(double wc) {
  Poly den = {1.0};
  for (int k = 1; k <= 4; ++k) {
    const double theta = (2.0 * k - 1.0) * kPi / 16.0;
    den = multiply(den, {1.0, 2.0 * std::sin(theta) * wc, wc * wc});
  }
  return make_tf({std::pow(wc, 8)}, den);
}

// ---------------------------------------------------------------------------------------------
// First order low-pass 1/(s/w0 + 1) at 1 kHz.

TEST(TustinDesign, FirstOrderLowPassMatchesExactBilinearFormula) {
  const double w0 = 100.0, rate = 1000.0, T = 1.0 / rate;
  const ContinuousTf tf = make_tf({1.0}, {1.0 / w0, 1.0});
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 1);
  EXPECT_EQ(q.section[0].B2, 0.0f);  // first-order section
  EXPECT_EQ(q.section[0].A2, 0.0f);
  // Delta form of 1 / (s / w0 + 1) with s = c d / (2 + d): (2 + d) / (d (c / w0 + 1) + 2), so
  // b0 = B1 / 2 = 1 / (c / w0 + 1) and A1 = 2 / (c / w0 + 1): each to float's u.
  const double a0 = 2.0 * rate / w0 + 1.0;
  EXPECT_NEAR(dbl(q.section[0].A1), 2.0 / a0, kU * 2.0 / a0);
  // Exact bilinear formula: H(z) = 1 / ((2/T)(z - 1)/(z + 1)/w0 + 1). Pole at z = 0.9048; the
  // float coefficients give cond ~ 2 + 2 at low frequency, so float_bound is ~ 5 u = 3e-7 there,
  // growing towards the numerator's zero at z = -1 (1.8e-6 at 3000 rad/s). (The z form: 1e-5.)
  for (double w : {0.0, 1.0, 10.0, 50.0, 100.0, 300.0, 1000.0, 3000.0}) {
    const Complex z = std::exp(Complex(0.0, w * T));
    const Complex exact = 1.0 / ((2.0 / T) * (z - 1.0) / (z + 1.0) / w0 + 1.0);
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), exact), float_bound(q, w, rate))
        << "w = " << w;
  }
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, 0.0, rate)), 1.0, 1e-6);  // DC gain 1
  // Without pre-warping the -3 dB point is warped: |H(w0)| = |H_c(j (2/T) tan(w0 T/2))|.
  const double warped = 2.0 * rate * std::tan(w0 * T / 2.0);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, w0, rate)),
              1.0 / std::sqrt(1.0 + (warped / w0) * (warped / w0)), 1e-6);
}

TEST(TustinDesign, FirstOrderLowPassPrewarpedIsExactAtPrewarpFrequency) {
  const double w0 = 100.0, rate = 1000.0;
  const ContinuousTf tf = make_tf({1.0}, {1.0 / w0, 1.0});
  const BiquadCascade q = design_ok(tf, rate, w0);
  const Complex at_w0 = biquad_cascade_response(q, w0, rate);
  // |d ln H| <= float_bound (~ 4e-7) moves |H| and arg H by at most that (relative, radians).
  EXPECT_NEAR(std::abs(at_w0), 1.0 / std::sqrt(2.0), float_bound(q, w0, rate) / std::sqrt(2.0));
  EXPECT_NEAR(std::arg(at_w0), -kPi / 4.0, float_bound(q, w0, rate));
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, 0.0, rate)), 1.0, 1e-6);
  for (double w : {1.0, 30.0, 300.0, 2000.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate, w0)),
              float_bound(q, w, rate));
  }
}

// ---------------------------------------------------------------------------------------------
// Actuator model with a right-half-plane zero.

TEST(TustinDesign, ActuatorModelAt10kHzMatchesContinuousWithin1e4) {
  const double rate = 10000.0;
  const ContinuousTf tf = make_tf({-5.014, 578.0}, {1.0, 35.59, 604.0});
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 1);
  EXPECT_NEAR(biquad_cascade_response(q, 0.0, rate).real(), 578.0 / 604.0, 1e-6 * 578.0 / 604.0);

  // The poles (|p| = 24.6 rad/s) sit at z ~ 1 - 2.5e-3, where the z form's float 1 + a1 + a2
  // (6.0e-6) was only held to 2^-25 absolute: 5e-3 relative, a 1.9e-3 response error near
  // 30 rad/s. In delta form A2 = 4 * 604 / (c^2 + 35.59 c + 604) IS that number, computed in
  // double and rounded once: relative error <= u.
  const double c = 2.0 * rate;
  const double a2_exact = 4.0 * 604.0 / (c * c + 35.59 * c + 604.0);
  EXPECT_NEAR(dbl(q.section[0].A2), a2_exact, kU * a2_exact);
  // cond <= ~ 1 + 1 / (2 zeta) per polynomial at the resonance (zeta = 0.72) and 2 at DC, so the
  // float part is < 1e-6; the warping bound at 100 rad/s is 1.5 * 1.6 * (0.01)^2 / 12 = 2e-5.
  // Their sum stays below 1e-4 over 1..100 rad/s (asserted), which is the requirement; measured
  // 1.5e-5 at 100 rad/s (z form: 1.9e-3).
  for (double w = 1.0; w <= 100.0; w += 1.0) {
    const double tolerance = warping_bound(tf, w, rate) + float_bound(q, w, rate);
    ASSERT_LT(tolerance, 1e-4) << "w = " << w;
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate),
                             continuous_response(tf, Complex(0.0, w))),
              tolerance)
        << "w = " << w;
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate)),
              float_bound(q, w, rate))
        << "w = " << w;
  }
}

TEST(TustinDesign, ActuatorModelAt2kHzMatchesContinuousWithin1e3) {
  // In delta form the float part no longer grows with the rate (it stays ~ 1e-7); at 2 kHz the
  // warping bound dominates, 1.5 |d ln H/d ln w| (0.05)^2 / 12 ~ 5e-4 at 100 rad/s: the total
  // stays below 1e-3 over 0..100 rad/s.
  const double rate = 2000.0;
  const ContinuousTf tf = make_tf({-5.014, 578.0}, {1.0, 35.59, 604.0});
  const BiquadCascade q = design_ok(tf, rate);
  for (double w = 1.0; w <= 100.0; w += 1.0) {
    const double tolerance = warping_bound(tf, w, rate) + float_bound(q, w, rate);
    ASSERT_LT(tolerance, 1e-3) << "w = " << w;
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate),
                             continuous_response(tf, Complex(0.0, w))),
              tolerance)
        << "w = " << w;
  }
}

// ---------------------------------------------------------------------------------------------
// The 6th-order H-infinity Q of the reference joint (designed against the identified actuator),
// with a real pole at 0.08 rad/s: at 10 kHz that pole sits at z = 1 - 8e-6. The z-form float
// cascade realised it with a 26 % magnitude error from 0.5 to 10 rad/s and a step that settled
// 29 % off its DC gain (which cost the simulated joint 12 dB of disturbance attenuation).

ContinuousTf reference_q() {
  return make_tf({0.0737584444437, 743.088098607, 51144.0925329, 1568272.66443, 23601966.4096,
                  146695737.141, 8873244.46541},
                 {1.0, 206.205098845, 15992.6599013, 684918.010037, 16384899.289, 151156184.749,
                  12199358.8847});
}

TEST(TustinDesign, SixthOrderQAt10kHzMatchesContinuousWithin1e4) {
  const double rate = 10000.0;
  const ContinuousTf tf = reference_q();
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 3);
  for (int i = 0; i < q.count; ++i) EXPECT_TRUE(biquad_is_stable(q.section[i])) << i;
  const double dc = tf.num[6] / tf.den[6];
  EXPECT_NEAR(biquad_cascade_response(q, 0.0, rate).real(), dc, 1e-6 * dc);
  // Log grid 0.05..100 rad/s, 40 points a decade. The slow pole pairs with a fast one
  // (A2 = 8e-8, A1 = 1e-2): cond stays ~ 2 per polynomial, so the float part is ~ 1e-6
  // (measured max 1e-7 below 10 rad/s); warping reaches 1e-5 at 100 rad/s. The derived
  // tolerance stays below 1e-4 everywhere (asserted), ten times under the 1e-3 requirement.
  for (int k = 0; k <= 130; ++k) {
    const double w = 0.05 * std::pow(10.0, k / 40.0);
    const double tolerance = warping_bound(tf, w, rate) + float_bound(q, w, rate);
    ASSERT_LT(tolerance, 1e-4) << "w = " << w;
    const Complex realised = biquad_cascade_response(q, w, rate);
    EXPECT_LT(relative_error(realised, continuous_response(tf, Complex(0.0, w))), tolerance)
        << "w = " << w;
    EXPECT_LT(relative_error(realised, tustin_image(tf, w, rate)), float_bound(q, w, rate))
        << "w = " << w;
  }
}

TEST(BiquadCascade, SixthOrderQStepSettlesToItsDcGainAt10kHz) {
  // A unit step from rest through the float runtime for 300 s: 24 time constants of the slowest
  // pole (0.081 rad/s), so the transient is below e^-24 = 4e-11 of its size. Then 1 s more,
  // every sample within compensated_bound() of the DC gain, and within the 1e-4 the servo asks
  // of Q. The plain float accumulators of the old runtime froze in their dead band,
  // ~ u A1 / A2 = 7e-3 relative for the slow section (measured 1.7e-3 off): shown below to miss
  // 1e-4, so the requirement is one the runtime's structure meets, not any float recursion.
  const double rate = 10000.0;
  const ContinuousTf tf = reference_q();
  const BiquadCascade q = design_ok(tf, rate);
  const double dc = tf.num[6] / tf.den[6];
  double bound = 0.0;
  const double error = settled_error(q, 1.0f, dc, 3000000, 10000, bound);
  EXPECT_LT(bound, 1e-4);
  EXPECT_LT(error, bound);
  BiquadState plain;
  float y = 0.0f;
  for (int k = 0; k < 3000000; ++k) y = uncompensated_step(q, plain, 1.0f);
  EXPECT_GT(std::abs(dbl(y) - dc) / dc, 1e-4) << "the plain runtime met 1e-4 too";
}

// ---------------------------------------------------------------------------------------------
// 8th order: four biquads.

TEST(TustinDesign, EighthOrderButterworthDecomposesIntoFourSections) {
  const double wc = 2.0 * kPi * 50.0, rate = 1000.0;
  const ContinuousTf tf = butterworth8(wc);
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 4);
  for (int i = 0; i < 4; ++i) EXPECT_NE(q.section[i].A2, 0.0f);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, 0.0, rate)), 1.0, 1e-6);
  // Exact Tustin image: only float rounding remains. The most resonant section (zeta = 0.195)
  // has cond ~ 1 + 1 / (2 zeta) = 3.6 at its resonance: float_bound stays below 3.5e-6 over the
  // grid, measured errors below a fifth of it (the z form's sensitivity 1 / (1 - |z|) = 17 per
  // coefficient needed 3e-5).
  for (double w : {1.0, 10.0, 50.0, 100.0, 200.0, 300.0, 314.0, 400.0, 600.0, 1000.0, 2000.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate)),
              float_bound(q, w, rate))
        << "w = " << w;
  }
  // Against the continuous response itself: warping bound plus the same float bound.
  for (double w : {1.0, 10.0, 30.0, 60.0, 100.0, 150.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate),
                             continuous_response(tf, Complex(0.0, w))),
              warping_bound(tf, w, rate) + float_bound(q, w, rate))
        << "w = " << w;
  }
}

TEST(TustinDesign, EighthOrderButterworthPrewarpedHasMinus3dBAtCutoff) {
  const double wc = 2.0 * kPi * 50.0, rate = 1000.0;
  const BiquadCascade q = design_ok(butterworth8(wc), rate, wc);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, wc, rate)), 1.0 / std::sqrt(2.0),
              float_bound(q, wc, rate) / std::sqrt(2.0));
}

TEST(TustinDesign, EighthOrderButterworthStepResponseSettlesToDcGain) {
  const BiquadCascade q = design_ok(butterworth8(2.0 * kPi * 50.0), 1000.0);
  BiquadState state;
  float y = 0.0f;
  float peak = 0.0f;
  // Slowest section: zeta wc = 0.195 * 314 = 61 /s, so 3000 samples (3 s) is 180 time constants;
  // then 1000 samples more within compensated_bound() (A2 ~ 0.1: a few u per section).
  for (int k = 0; k < 3000; ++k) {
    y = biquad_cascade_step(q, state, 1.0f);
    peak = std::fmax(peak, y);
  }
  for (int k = 0; k < 1000; ++k) {
    const double bound = compensated_bound(q, state, 1.0f);
    ASSERT_LT(bound, 1e-5);
    y = biquad_cascade_step(q, state, 1.0f);
    ASSERT_NEAR(static_cast<double>(y), 1.0, bound) << "sample " << k;
  }
  EXPECT_GT(peak, 1.05f);  // an 8th-order Butterworth overshoots its step (about 14 %) ...
  EXPECT_LT(peak, 1.25f);  // ... but boundedly
}

// ---------------------------------------------------------------------------------------------
// Zeros at s = 0 and pole/zero count mismatches.

TEST(TustinDesign, FirstOrderHighPassHasZeroDcAndUnitHighFrequencyGain) {
  const double rate = 1000.0;
  const ContinuousTf tf = make_tf({1.0, 0.0}, {1.0, 10.0});
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 1);
  EXPECT_EQ(q.section[0].B1, 0.0f);  // the zero at s = 0 is exactly at d = 0
  EXPECT_EQ(std::abs(biquad_cascade_response(q, 0.0, rate)), 0.0);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, kPi * rate, rate)), 1.0, 1e-6);  // z = -1
  for (double w : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate)),
              float_bound(q, w, rate, Normalised::kAtNyquist));
  }
  // A step decays as exp(-10 t), to 2e-9 after 2 s. What remains is the accumulator's dead
  // band: s1 -> -b0 (in [0.5, 1), half ulp 2^-25) stops once |A1 y| (its increment, B1 = 0) is
  // below 2^-25: |y| <= 2^-25 / A1 = 3e-6 (A1 = 0.01). (z form: 2 u / (1 + a1) = 1.2e-5.)
  BiquadState state;
  float y = 0.0f;
  for (int k = 0; k < 2000; ++k) y = biquad_cascade_step(q, state, 1.0f);
  EXPECT_NEAR(static_cast<double>(y), 0.0, 1.01 * 0x1p-25 / dbl(q.section[0].A1) + 2e-9);
}

TEST(TustinDesign, SecondOrderHighPassAndBandPass) {
  const double rate = 1000.0;
  const ContinuousTf high_pass = make_tf({3.0, 0.0, 0.0}, {1.0, 14.0, 100.0});
  const BiquadCascade hp = design_ok(high_pass, rate);
  ASSERT_EQ(hp.count, 1);
  EXPECT_EQ(std::abs(biquad_cascade_response(hp, 0.0, rate)), 0.0);
  EXPECT_NEAR(std::abs(biquad_cascade_response(hp, kPi * rate, rate)), 3.0, 3e-6);
  // Band-pass: numerator s of lower order than the quadratic denominator.
  const ContinuousTf band_pass = make_tf({2.0, 0.0}, {1.0, 2.0, 100.0});
  const BiquadCascade bp = design_ok(band_pass, rate);
  ASSERT_EQ(bp.count, 1);
  EXPECT_EQ(std::abs(biquad_cascade_response(bp, 0.0, rate)), 0.0);
  for (double w : {1.0, 5.0, 10.0, 20.0, 100.0, 1000.0}) {
    const Complex hp_image = tustin_image(high_pass, w, rate);
    const Complex bp_image = tustin_image(band_pass, w, rate);
    EXPECT_LT(relative_error(biquad_cascade_response(hp, w, rate), hp_image),
              float_bound(hp, w, rate, Normalised::kAtNyquist));
    EXPECT_LT(relative_error(biquad_cascade_response(bp, w, rate), bp_image),
              float_bound(bp, w, rate, Normalised::kNowhere));
  }
}

TEST(TustinDesign, MixedOrdersAndOddDegree) {
  const double rate = 1000.0;
  const Poly real_poles = multiply(multiply({1.0, 10.0}, {1.0, 20.0}), {1.0, 50.0});
  const ContinuousTf cases[] = {
      // one zero, four poles (a complex pair and two real ones)
      make_tf({1.0, 30.0}, multiply(multiply({1.0, 10.0}, {1.0, 20.0}), {1.0, 10.0, 400.0})),
      // three real poles: a real pair and a first-order leftover section
      make_tf({1e4}, real_poles),
      // three zeros over three poles, odd degree
      make_tf(multiply(multiply({1.0, 30.0}, {1.0, 40.0}), {1.0, 60.0}), real_poles),
      // a complex zero pair (notch at 50 rad/s) over a real pair and a first-order pole
      make_tf(multiply({1.0, 0.0, 2500.0}, {0.5}), multiply({1.0, 40.0, 2500.0}, {1.0, 80.0})),
      // slow poles (1, 2, 5 rad/s at 1 kHz): poorly conditioned in the z form, not in delta form
      make_tf({10.0}, multiply(multiply({1.0, 1.0}, {1.0, 2.0}), {1.0, 5.0})),
  };
  for (int i = 0; i < 5; ++i) {
    const ContinuousTf& tf = cases[i];
    const BiquadCascade q = design_ok(tf, rate);
    EXPECT_EQ(q.count, 2) << "case " << i;
    const double dc = tf.num[tf.num_len - 1] / tf.den[tf.den_len - 1];
    EXPECT_NEAR(biquad_cascade_response(q, 0.0, rate).real(), dc, 1e-6 * std::abs(dc));
    // (Not next to the notch of case 3: there the relative error is the zero's position error
    // over the distance to it, checked separately below.)
    for (double w : {0.5, 3.0, 10.0, 30.0, 100.0, 1000.0}) {
      EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate)),
                float_bound(q, w, rate))
          << "case " << i << " w = " << w;
    }
  }
  // Notch depth (case 3, zeros at +-50j). Its discrete image sits at w_n = 2 rate atan(50 / c)
  // (c = 2 rate). In delta form the numerator is b0 d^2 + B d + B (B1 == B2: one double rounded
  // once), i.e. z form b2 == b0: the float zeros stay exactly on |z| = 1, at cos theta =
  // 1 - B / (2 b0). Rounding b0 and B moves theta by <= 2 u (B / b0) / (2 sin theta) = 3e-9 rad,
  // i.e. 3e-6 rad/s, so |H(w_n)| / |H(0)| ~ 2 * 50 * 3e-6 / 2500 = 1.2e-7. Bound used: 1e-6
  // (the z form needed 1e-3).
  {
    const BiquadCascade notch = design_ok(cases[3], rate);
    const int s = notch.section[0].B2 == notch.section[0].B1 ? 0 : 1;
    EXPECT_EQ(notch.section[s].B1, notch.section[s].B2);
    const double w_n = 2.0 * rate * std::atan(50.0 / (2.0 * rate));
    EXPECT_LT(std::abs(biquad_cascade_response(notch, w_n, rate)) /
                  std::abs(biquad_cascade_response(notch, 0.0, rate)),
              1e-6);
  }
  // Three real poles make exactly one first-order section (B2 = A2 = 0).
  const BiquadCascade q = design_ok(cases[1], rate);
  int first_order_count = 0;
  for (int i = 0; i < q.count; ++i) first_order_count += first_order(q.section[i]) ? 1 : 0;
  EXPECT_EQ(first_order_count, 1);
}

// ---------------------------------------------------------------------------------------------
// Pure gains.

TEST(TustinDesign, ConstantTransferFunctionsArePureGains) {
  BiquadCascade q;
  ASSERT_EQ(tustin_design(make_tf({1.0}, {1.0}), 1000.0, 0.0, q), FilterDesignError::kOk);
  EXPECT_EQ(q.count, 0);
  EXPECT_EQ(q.gain, 1.0f);
  BiquadState state;
  EXPECT_EQ(biquad_cascade_step(q, state, 0.375f), 0.375f);

  ASSERT_EQ(tustin_design(make_tf({0.0}, {1.0}), 1000.0, 0.0, q), FilterDesignError::kOk);
  EXPECT_EQ(q.count, 0);
  EXPECT_EQ(q.gain, 0.0f);
  EXPECT_EQ(biquad_cascade_step(q, state, 0.375f), 0.0f);

  ASSERT_EQ(tustin_design(make_tf({3.0}, {4.0}), 1000.0, 0.0, q), FilterDesignError::kOk);
  EXPECT_EQ(q.count, 0);
  EXPECT_EQ(q.gain, 0.75f);

  // An identically zero numerator over a stable denominator is also Q = 0.
  ASSERT_EQ(tustin_design(make_tf({0.0, 0.0}, {1.0, 5.0}), 1000.0, 0.0, q), FilterDesignError::kOk);
  EXPECT_EQ(q.count, 0);
  EXPECT_EQ(q.gain, 0.0f);
}

TEST(TustinDesign, LeadingZerosOfNumeratorAreStripped) {
  const double rate = 1000.0;
  const ContinuousTf padded = make_tf({0.0, 0.0, 2.0}, {1.0, 2.0});
  const ContinuousTf plain = make_tf({2.0}, {1.0, 2.0});
  const BiquadCascade a = design_ok(padded, rate);
  const BiquadCascade b = design_ok(plain, rate);
  EXPECT_TRUE(same(a, b));
}

// ---------------------------------------------------------------------------------------------
// Rejections: each returns its error and leaves `out` untouched.

BiquadCascade sentinel() {
  BiquadCascade q;
  q.count = 3;
  q.gain = 42.5f;
  for (int i = 0; i < kMaxBiquads; ++i) {
    q.section[i] = {0.5f + static_cast<float>(i), -0.25f, 0.125f, 0.0625f, -static_cast<float>(i)};
  }
  return q;
}

void expect_rejected(const ContinuousTf& tf, double rate, double prewarp, FilterDesignError error,
                     const char* what) {
  BiquadCascade out = sentinel();
  EXPECT_EQ(tustin_design(tf, rate, prewarp, out), error) << what;
  EXPECT_TRUE(same(out, sentinel())) << what << ": out was modified";
}

TEST(TustinDesign, RejectsInvalidInputsAndLeavesOutputUnchanged) {
  using E = FilterDesignError;
  const ContinuousTf good = make_tf({1.0}, {1.0, 1.0});
  ContinuousTf empty_num = good;
  empty_num.num_len = 0;
  ContinuousTf empty_den = good;
  empty_den.den_len = 0;
  expect_rejected(empty_num, 1000.0, 0.0, E::kEmpty, "empty numerator");
  expect_rejected(empty_den, 1000.0, 0.0, E::kEmpty, "empty denominator");
  expect_rejected(make_tf({kNaN}, {1.0, 1.0}), 1000.0, 0.0, E::kNotFinite, "NaN");
  expect_rejected(make_tf({1.0}, {1.0, kInf}), 1000.0, 0.0, E::kNotFinite, "Inf");
  expect_rejected(make_tf({1.0}, {0.0, 1.0, 2.0}), 1000.0, 0.0, E::kLeadingZero, "den leading 0");
  expect_rejected(make_tf({1.0}, {0.0}), 1000.0, 0.0, E::kLeadingZero, "den identically 0");
  expect_rejected(make_tf({1.0, 0.0, 0.0}, {1.0, 1.0}), 1000.0, 0.0, E::kImproper, "improper");

  // Order 9: ten coefficients do not fit a ContinuousTf ...
  const double ten[10] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  ContinuousTf untouched = good;
  EXPECT_FALSE(make_continuous_tf(ten, 1, ten, 10, untouched));
  EXPECT_EQ(untouched.den_len, good.den_len);
  // ... and a hand-made one that claims ten is rejected without reading past the arrays.
  ContinuousTf too_long = good;
  too_long.den_len = kMaxFilterOrder + 2;
  expect_rejected(too_long, 1000.0, 0.0, E::kTooHighOrder, "order 9");

  expect_rejected(make_tf({1.0}, {1.0, -1.0}), 1000.0, 0.0, E::kUnstable, "pole at s = 1");
  expect_rejected(make_tf({1.0}, {1.0, -0.1, 4.0}), 1000.0, 0.0, E::kUnstable, "unstable pair");
  // s^3 + s^2 + s + 2: all coefficients positive, yet Routh gives 1, 1, -1, 2: unstable pair.
  expect_rejected(make_tf({1.0}, {1.0, 1.0, 1.0, 2.0}), 1000.0, 0.0, E::kUnstable, "Routh");
  expect_rejected(make_tf({1.0}, {1.0, 0.0}), 1000.0, 0.0, E::kUnstable, "pole at 0");
  expect_rejected(make_tf({1.0}, {1.0, 0.0, 1.0}), 1000.0, 0.0, E::kUnstable, "poles at +-j");
  // (s + 1)(s^2 + 1): all coefficients positive, marginal pair found from the roots.
  expect_rejected(make_tf({1.0}, {1.0, 1.0, 1.0, 1.0}), 1000.0, 0.0, E::kUnstable, "marginal");

  for (double rate : {0.0, -1.0, kNaN, kInf}) {
    expect_rejected(good, rate, 0.0, E::kBadRate, "bad rate");
  }
  for (double prewarp : {-1.0, kNaN, kInf, kPi * 1000.0, 4000.0}) {
    expect_rejected(good, 1000.0, prewarp, E::kBadPrewarp, "bad prewarp");
  }
  // Just below Nyquist is accepted.
  BiquadCascade q;
  EXPECT_EQ(tustin_design(good, 1000.0, 0.99 * kPi * 1000.0, q), E::kOk);
}

TEST(TustinDesign, ErrorMessages) {
  using E = FilterDesignError;
  const E all[] = {
      E::kOk,           E::kEmpty,    E::kNotFinite, E::kLeadingZero, E::kImproper,
      E::kTooHighOrder, E::kUnstable, E::kBadRate,   E::kBadPrewarp,  E::kRootFindingFailed};
  for (E a : all) {
    ASSERT_NE(to_string(a), nullptr);
    EXPECT_GT(std::strlen(to_string(a)), 1u);
    for (E b : all) {
      if (a != b) {
        EXPECT_STRNE(to_string(a), to_string(b));
      }
    }
  }
  EXPECT_NE(std::strstr(to_string(E::kUnstable), "Q must be stable"), nullptr);
}

// ---------------------------------------------------------------------------------------------
// Settling.

TEST(BiquadCascade, SettleGivesSteadyStateFromTheFirstSample) {
  const float x = 0.7f;
  // Butterworth (DC gain 1) and a lead-lag with DC gain 2.5 at 1 kHz: settle puts each state at
  // the fixed point rounded to float (a few u); the increments that rounding leaves are far
  // below half an ulp of the accumulators (dead band ~ u per section here), so the state stays
  // put: 1e-6 covers it.
  const BiquadCascade filters[] = {
      design_ok(butterworth8(2.0 * kPi * 50.0), 1000.0),
      design_ok(make_tf({0.25, 5.0}, {0.1, 2.0}), 1000.0),
  };
  const double dc_gain[] = {1.0, 2.5};
  for (int f = 0; f < 2; ++f) {
    BiquadState state;
    biquad_cascade_settle(filters[f], state, x);
    const double expected = dc_gain[f] * static_cast<double>(x);
    for (int k = 0; k < 2000; ++k) {
      const double y = static_cast<double>(biquad_cascade_step(filters[f], state, x));
      ASSERT_NEAR(y, expected, 1e-6 * expected) << "filter " << f << " sample " << k;
    }
  }
}

TEST(BiquadCascade, SettleOnSlowPolesAtHighRate) {
  // The actuator model at 10 kHz. The z form drifted to its own fixed point, ~2e-3 off (state
  // rounding amplified at DC by 1 / (1 + a1 + a2) = 1.7e5). In delta form settle's rounding
  // (a few u) leaves an s2 increment of ~ A2 * u * y = 4e-13, far below half an ulp of
  // s2 ~ 4e-3 (2.3e-10): the state is frozen from the first sample, so every sample of 2 s
  // matches the DC gain to a few u; 1e-6 covers it.
  const BiquadCascade q = design_ok(make_tf({-5.014, 578.0}, {1.0, 35.59, 604.0}), 10000.0);
  const double expected = 578.0 / 604.0;
  BiquadState state;
  biquad_cascade_settle(q, state, 1.0f);
  for (int k = 0; k < 20000; ++k) {
    const double y = static_cast<double>(biquad_cascade_step(q, state, 1.0f));
    ASSERT_NEAR(y, expected, 1e-6 * expected) << "sample " << k;
  }
  // From rest instead, the step ends within compensated_bound() after 10 s (the slow pair's
  // zeta w = 17.8 /s: 178 time constants); the plain accumulators' dead band was
  // ulp(s2) / (2 A2) = 3.9e-5.
  double bound = 0.0;
  const double error = settled_error(q, 1.0f, expected, 100000, 10000, bound);
  EXPECT_LT(bound, 1e-5);
  EXPECT_LT(error, bound);
}

TEST(BiquadCascade, SettleOnHighPassGivesZero) {
  const BiquadCascade q = design_ok(make_tf({1.0, 0.0}, {1.0, 10.0}), 1000.0);
  BiquadState state;
  biquad_cascade_settle(q, state, 2.0f);
  for (int k = 0; k < 100; ++k) {
    EXPECT_NEAR(static_cast<double>(biquad_cascade_step(q, state, 2.0f)), 0.0, 1e-6);
  }
}

// ---------------------------------------------------------------------------------------------
// z-form conversion and the delta-form stability test.

TEST(Biquad, FromZConvertsToDeltaForm) {
  // First order y = 0.01 x + 0.99 y[-1]: B1 = b0 + b1 = 0.01, A1 = 1 + a1 = 0.01, B2 = A2 = 0.
  const Biquad lag = biquad_from_z(0.01, 0.0, 0.0, -0.99, 0.0);
  EXPECT_EQ(lag.b0, 0.01f);
  EXPECT_NEAR(dbl(lag.B1), 0.01, kU * 0.01);
  EXPECT_NEAR(dbl(lag.A1), 0.01, kU * 0.01);
  EXPECT_EQ(lag.B2, 0.0f);
  EXPECT_EQ(lag.A2, 0.0f);
  // The default section is the z form's identity b0 = 1: stable (pole at z = 0), unit gain.
  const Biquad identity = biquad_from_z(1.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_TRUE(identity.b0 == Biquad{}.b0 && identity.B1 == Biquad{}.B1 &&
              identity.B2 == Biquad{}.B2 && identity.A1 == Biquad{}.A1 &&
              identity.A2 == Biquad{}.A2);
  EXPECT_TRUE(biquad_is_stable(Biquad{}));
  BiquadCascade unit;
  unit.count = 1;
  unit.gain = 1.0f;
  BiquadState unit_state;
  for (float x : {0.25f, -3.0f, 7.5f}) EXPECT_EQ(biquad_cascade_step(unit, unit_state, x), x);
  EXPECT_LT(std::abs(biquad_cascade_response(unit, 300.0, 1000.0) - 1.0), 1e-15);
  // A resonant second-order section: its response equals the z form's (evaluated in double)
  // within float_bound (no re-normalisation here).
  const double b0 = 0.2, b1 = -0.1, b2 = 0.05, a1 = -1.6, a2 = 0.81;  // poles |z| = 0.9
  BiquadCascade q;
  q.count = 1;
  q.gain = 1.0f;
  q.section[0] = biquad_from_z(b0, b1, b2, a1, a2);
  EXPECT_NEAR(dbl(q.section[0].A1), 2.0 + a1, kU * 0.4);
  EXPECT_NEAR(dbl(q.section[0].A2), 1.0 + a1 + a2, kU * 0.21);
  EXPECT_NEAR(dbl(q.section[0].B1), 2.0 * b0 + b1, kU * 0.3);
  EXPECT_NEAR(dbl(q.section[0].B2), b0 + b1 + b2, kU * 0.15);
  for (double w : {0.0, 10.0, 100.0, 300.0, 1000.0, 3000.0}) {
    const Complex z1 = std::exp(Complex(0.0, -w / 1000.0));
    const Complex z_form = (b0 + z1 * (b1 + z1 * b2)) / (1.0 + z1 * (a1 + z1 * a2));
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, 1000.0), z_form),
              float_bound(q, w, 1000.0, Normalised::kNowhere))
        << "w = " << w;
  }
}

// The z-form triangle |a2| < 1, |a1| < 1 + a2 (in double), for comparison.
bool triangle(double a1, double a2) { return std::abs(a2) < 1.0 && std::abs(a1) < 1.0 + a2; }

TEST(Biquad, StabilityIsDecidedInDeltaForm) {
  const auto delta = [](float A1, float A2, float B2 = 1.0f) {
    return Biquad{1.0f, 0.0f, B2, A1, A2};
  };
  // Stable region 0 < A2 < A1 < 2 + A2 / 2, and each edge excluded.
  EXPECT_TRUE(biquad_is_stable(delta(0.5f, 0.1f)));
  EXPECT_FALSE(biquad_is_stable(delta(0.0f, 0.0f, 0.0f)));  // z^2 - 2z + 1: double pole at 1
  EXPECT_FALSE(biquad_is_stable(delta(0.5f, 0.0f)));        // a pole at z = 1 (B2 != 0)
  EXPECT_FALSE(biquad_is_stable(delta(0.5f, -0.01f)));      // a real pole above 1
  EXPECT_FALSE(biquad_is_stable(delta(0.5f, 0.5f)));        // a2 = 1: a pair on |z| = 1
  EXPECT_FALSE(biquad_is_stable(delta(0.4f, 0.5f)));        // a2 > 1
  EXPECT_FALSE(biquad_is_stable(delta(4.0f, 4.0f)));        // z^2 + 2z + 1: double pole at -1
  EXPECT_TRUE(biquad_is_stable(delta(2.0f, 0.25f)));        // 2 A1 - 4 = 0 < A2
  EXPECT_FALSE(biquad_is_stable(delta(2.5f, 1.0f)));        // 2 A1 - 4 = A2: a pole at z = -1
  // First order (A2 = B2 = 0): the pole 1 - A1 inside iff 0 < A1 < 2.
  EXPECT_TRUE(biquad_is_stable(delta(0.01f, 0.0f, 0.0f)));
  EXPECT_TRUE(biquad_is_stable(delta(1.99f, 0.0f, 0.0f)));
  EXPECT_FALSE(biquad_is_stable(delta(2.0f, 0.0f, 0.0f)));
  EXPECT_FALSE(biquad_is_stable(delta(-0.01f, 0.0f, 0.0f)));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(biquad_is_stable(delta(nan, 0.1f)));
  EXPECT_FALSE(biquad_is_stable(delta(0.5f, nan)));
  EXPECT_FALSE(biquad_is_stable(delta(nan, 0.0f, 0.0f)));
  // A very slow stable pair (poles at z = 1 - 1e-5 and 1 - 1e-7): A1 = 1.01e-5, A2 = 1e-12.
  // Float z-form a1, a2 would put it on the triangle's edge (1 + a1 + a2 rounds to 0 or
  // below); the delta coefficients decide it exactly.
  EXPECT_TRUE(biquad_is_stable(delta(1.01e-5f, 1e-12f)));
  const double a1_float = dbl(static_cast<float>(-2.0 + 1.01e-5));
  const double a2_float = dbl(static_cast<float>(1.0 - 1.01e-5 + 1e-12));
  EXPECT_EQ(std::fmod(1.0 + a1_float + a2_float, 0x1p-24), 0.0);  // cannot be 1e-12
  // Grid over the (a1, a2) plane against the triangle, away from its edges (margin 1e-6).
  int checked = 0;
  for (int i = -25; i <= 25; ++i) {
    for (int j = -13; j <= 13; ++j) {
      const double a1 = 2.5 * i / 25.0 + 1e-3, a2 = 1.3 * j / 13.0 + 1e-3;
      const double edge = std::min(
          {std::abs(std::abs(a2) - 1.0), std::abs(1.0 + a1 + a2), std::abs(1.0 - a1 + a2)});
      if (edge < 1e-6) continue;
      EXPECT_EQ(biquad_is_stable(biquad_from_z(1.0, 0.0, 1.0, a1, a2)), triangle(a1, a2))
          << "a1 = " << a1 << ", a2 = " << a2;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  // Every section tustin_design makes is stable by this test.
  for (const BiquadCascade& q :
       {design_ok(butterworth8(2.0 * kPi * 50.0), 1000.0), design_ok(reference_q(), 10000.0),
        design_ok(make_tf({10.0}, {1.0, 1.0}), 10000.0)}) {
    for (int i = 0; i < q.count; ++i) EXPECT_TRUE(biquad_is_stable(q.section[i])) << i;
  }
}

}  // namespace
}  // namespace jtf
