// Tests of the biquad cascade and its Tustin design (the JTF filter Q(s) of eq. 26).
//
// Tolerances come from two error sources, each bounded from theory:
//  * Tustin frequency warping: the discrete response at w equals the continuous one at
//    w_a = c tan(w T / 2) (c = 2/T), i.e. w_a = w (1 + (w T)^2 / 12 + ...). The relative error
//    against H(jw) is therefore about |d ln H / d ln w| * (w T)^2 / 12 (bound used: 1.5 times
//    that, the factor covering the next term of the series).
//  * Float coefficients: every coefficient is rounded to float (unit round-off u = 2^-24), which
//    moves the response by a few u times the section's sensitivity; for well-placed poles this is
//    <= 3e-5 (stated per test). Poles close to z = 1 (slow poles at a high rate, e.g. 25 rad/s at
//    10 kHz) are dominated by the float grid of 1 + a1 + a2: see float_bound() and the actuator
//    test.
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/biquad.hpp"

namespace jtf {
namespace {

using Complex = std::complex<double>;
using Poly = std::vector<double>;

constexpr double kPi = 3.14159265358979323846;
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

// Float-coefficient bound against the exact Tustin image. A section's DC denominator
// q_i = 1 + a1 + a2 lies on a float grid of 2^-24 (a1 in [-2, -1), a2 in [0.5, 1)), so it is held
// to 2^-25 at best; once the overall gain is re-normalised the response-shape error this causes
// is (dq/q_i)(1 - q_i/D_i(z)), at most 2 * 2^-25 / q_i where |D_i| >= q_i. The other roundings add
// a few u = 2^-24 times modest sensitivities: 2e-5 covers them for the filters below.
double float_bound(const BiquadCascade& q) {
  double bound = 2e-5;
  for (int i = 0; i < q.count; ++i) {
    const double q_dc = 1.0 + static_cast<double>(q.section[i].a1) +
                        static_cast<double>(q.section[i].a2);
    bound += std::ldexp(1.0, -24) / q_dc;
  }
  return bound;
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
  EXPECT_EQ(q.section[0].b2, 0.0f);  // first-order section
  EXPECT_EQ(q.section[0].a2, 0.0f);
  // Exact bilinear formula: H(z) = 1 / ((2/T)(z - 1)/(z + 1)/w0 + 1). Pole at z = 0.9048: the
  // float coefficients give a relative error of a few u / (1 - 0.9048) < 1e-5.
  for (double w : {0.0, 1.0, 10.0, 50.0, 100.0, 300.0, 1000.0, 3000.0}) {
    const Complex z = std::exp(Complex(0.0, w * T));
    const Complex exact = 1.0 / ((2.0 / T) * (z - 1.0) / (z + 1.0) / w0 + 1.0);
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), exact), 1e-5) << "w = " << w;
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
  EXPECT_NEAR(std::abs(at_w0), 1.0 / std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(std::arg(at_w0), -kPi / 4.0, 1e-5);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, 0.0, rate)), 1.0, 1e-6);
  for (double w : {1.0, 30.0, 300.0, 2000.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate, w0)),
              1e-5);
  }
}

// ---------------------------------------------------------------------------------------------
// Actuator model with a right-half-plane zero.

TEST(TustinDesign, ActuatorModelAt10kHzMatchesContinuous) {
  const double rate = 10000.0;
  const ContinuousTf tf = make_tf({-5.014, 578.0}, {1.0, 35.59, 604.0});
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 1);
  EXPECT_NEAR(biquad_cascade_response(q, 0.0, rate).real(), 578.0 / 604.0, 1e-6 * 578.0 / 604.0);

  // Float-coefficient error. The poles (|p| = 24.6 rad/s) sit at z ~ 1 - 2.5e-3, so
  // q_dc = 1 + a1 + a2 = 4 * 604 / (c^2 + 35.59 c + 604) = 6.0e-6 while a1 ~ -2 and a2 ~ 1:
  // float a1, a2 put q_dc on a grid of 2^-24, so q_dc can only be held to |dq| <= 2^-25, i.e.
  // 5e-3 relative in the worst case. With the DC gain re-normalised, the response-shape error
  // is (dq / q_dc) (1 - q_dc / D(z)) to first order, and |D(z)| >= q_dc here (zeta = 0.72 >
  // 1/sqrt 2, so |den(jw)| grows with w), hence <= 2 |dq| / q_dc. We measure dq from the float
  // coefficients and add 1e-4 for the remaining terms: the a1 term u |a1| |1 - 1/z| / |D(z)| is
  // <= 4e-5 here (largest at the resonance, |1 - 1/z| = 2.5e-3, |D| ~ 1.4 q_dc), the numerator's
  // is smaller (its coefficients are not near 1). So a flat 1e-3 cannot be guaranteed at 10 kHz
  // with float coefficients (measured: 1.9e-3 near 30 rad/s); see the 2 kHz test for 1e-3.
  const double c = 2.0 * rate;
  const double q_exact = 4.0 * 604.0 / (c * c + 35.59 * c + 604.0);
  const double q_float = 1.0 + static_cast<double>(q.section[0].a1) +
                         static_cast<double>(q.section[0].a2);
  const double dq_relative = std::abs(q_float - q_exact) / q_exact;
  EXPECT_LT(dq_relative, std::ldexp(1.0, -25) / q_exact * 1.01);  // the best the float grid allows
  for (double w = 1.0; w <= 100.0; w += 1.0) {
    const double tolerance = warping_bound(tf, w, rate) + 2.0 * dq_relative + 1e-4;
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate),
                             continuous_response(tf, Complex(0.0, w))),
              tolerance)
        << "w = " << w;
  }
}

TEST(TustinDesign, ActuatorModelAt2kHzMatchesContinuousWithin1e3) {
  // The float bound grows as rate^2 (q_dc = 4 * 604 / c^2) and the warping bound falls as
  // 1/rate^2; near 2 kHz their sum is smallest. There q_dc = 1.5e-4 (float bound 4.2e-4) and the
  // warping bound at 100 rad/s is 1.5 |d ln H/d ln w| (0.05)^2 / 12 ~ 5e-4: the worst-case total
  // stays below 1e-3 over 0..100 rad/s, which is what the 1e-3 requirement needs.
  const double rate = 2000.0;
  const ContinuousTf tf = make_tf({-5.014, 578.0}, {1.0, 35.59, 604.0});
  const BiquadCascade q = design_ok(tf, rate);
  for (double w = 1.0; w <= 100.0; w += 1.0) {
    const double tolerance = warping_bound(tf, w, rate) + float_bound(q);
    ASSERT_LT(tolerance, 1e-3) << "w = " << w;
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate),
                             continuous_response(tf, Complex(0.0, w))),
              tolerance)
        << "w = " << w;
  }
}

// ---------------------------------------------------------------------------------------------
// 8th order: four biquads.

TEST(TustinDesign, EighthOrderButterworthDecomposesIntoFourSections) {
  const double wc = 2.0 * kPi * 50.0, rate = 1000.0;
  const ContinuousTf tf = butterworth8(wc);
  const BiquadCascade q = design_ok(tf, rate);
  ASSERT_EQ(q.count, 4);
  for (int i = 0; i < 4; ++i) EXPECT_NE(q.section[i].a2, 0.0f);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, 0.0, rate)), 1.0, 1e-6);
  // Exact Tustin image: only float rounding remains. The most resonant section (zeta = 0.195)
  // has poles at |z| = 0.94, sensitivity ~ 1/(1 - |z|) = 17 per coefficient: 5 u * 17 * 4
  // sections = 2e-5; we use 3e-5. (Here every q_dc is ~0.08, so float_bound adds nothing.)
  for (double w : {1.0, 10.0, 50.0, 100.0, 200.0, 300.0, 314.0, 400.0, 600.0, 1000.0, 2000.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate)),
              3e-5)
        << "w = " << w;
  }
  // Against the continuous response itself: warping bound plus the same 3e-5.
  for (double w : {1.0, 10.0, 30.0, 60.0, 100.0, 150.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate),
                             continuous_response(tf, Complex(0.0, w))),
              warping_bound(tf, w, rate) + 3e-5)
        << "w = " << w;
  }
}

TEST(TustinDesign, EighthOrderButterworthPrewarpedHasMinus3dBAtCutoff) {
  const double wc = 2.0 * kPi * 50.0, rate = 1000.0;
  const BiquadCascade q = design_ok(butterworth8(wc), rate, wc);
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, wc, rate)), 1.0 / std::sqrt(2.0), 3e-5);
}

TEST(TustinDesign, EighthOrderButterworthStepResponseSettlesToDcGain) {
  const BiquadCascade q = design_ok(butterworth8(2.0 * kPi * 50.0), 1000.0);
  BiquadState state;
  float y = 0.0f;
  float peak = 0.0f;
  // Slowest section: zeta wc = 0.195 * 314 = 61 /s, so 3000 samples (3 s) is 180 time constants.
  for (int k = 0; k < 3000; ++k) {
    y = biquad_cascade_step(q, state, 1.0f);
    peak = std::fmax(peak, y);
  }
  EXPECT_NEAR(static_cast<double>(y), 1.0, 1e-5);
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
  EXPECT_EQ(std::abs(biquad_cascade_response(q, 0.0, rate)), 0.0);       // b0 + b1 == 0 exactly
  EXPECT_NEAR(std::abs(biquad_cascade_response(q, kPi * rate, rate)), 1.0, 1e-6);  // z = -1
  for (double w : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    EXPECT_LT(relative_error(biquad_cascade_response(q, w, rate), tustin_image(tf, w, rate)),
              float_bound(q));
  }
  // A step decays as exp(-10 t), to 2e-9 after 2 s. What remains is float rounding: about u per
  // sample injected into s1 (|s1| ~ 1), amplified at DC by 1/(1 + a1) = 100: bound 2 u / (1 + a1).
  BiquadState state;
  float y = 0.0f;
  for (int k = 0; k < 2000; ++k) y = biquad_cascade_step(q, state, 1.0f);
  const double rounding = 2.0 * std::ldexp(1.0, -24) / (1.0 + static_cast<double>(q.section[0].a1));
  EXPECT_NEAR(static_cast<double>(y), 0.0, rounding + 2e-9);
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
    EXPECT_LT(relative_error(biquad_cascade_response(hp, w, rate), tustin_image(high_pass, w, rate)),
              float_bound(hp));
    EXPECT_LT(relative_error(biquad_cascade_response(bp, w, rate), tustin_image(band_pass, w, rate)),
              float_bound(bp));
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
      // slow poles (1, 2, 5 rad/s at 1 kHz): poorly conditioned in float, still within the bound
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
                float_bound(q))
          << "case " << i << " w = " << w;
    }
  }
  // Notch depth (case 3, zeros at +-50j). Its discrete image sits at w_n = 2 rate atan(50 / c)
  // (c = 2 rate); float b1 moves the zero angle by ~ u / sin(w_n T) = 1.2e-6 rad, i.e. 1.2e-3 rad/s,
  // so |H(w_n)| / |H(0)| ~ 2 * 50 * 1.2e-3 / 2500 = 5e-5. Bound used: 1e-3.
  {
    const BiquadCascade notch = design_ok(cases[3], rate);
    const double w_n = 2.0 * rate * std::atan(50.0 / (2.0 * rate));
    EXPECT_LT(std::abs(biquad_cascade_response(notch, w_n, rate)) /
                  std::abs(biquad_cascade_response(notch, 0.0, rate)),
              1e-3);
  }
  // Three real poles make exactly one first-order section (b2 = a2 = 0).
  const BiquadCascade q = design_ok(cases[1], rate);
  int first_order = 0;
  for (int i = 0; i < q.count; ++i) {
    first_order += (q.section[i].a2 == 0.0f && q.section[i].b2 == 0.0f) ? 1 : 0;
  }
  EXPECT_EQ(first_order, 1);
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
  const E all[] = {E::kOk,        E::kEmpty,     E::kNotFinite, E::kLeadingZero,
                   E::kImproper,  E::kTooHighOrder, E::kUnstable, E::kBadRate,
                   E::kBadPrewarp, E::kRootFindingFailed};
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
  // Butterworth (DC gain 1) and a lead-lag with DC gain 2.5 at 1 kHz: float rounding in the
  // recursion is amplified at DC by at most 1/(1 + a1 + a2) ~ 10, far below 1e-5.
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
      ASSERT_NEAR(y, expected, 1e-5 * expected) << "filter " << f << " sample " << k;
    }
  }
}

TEST(BiquadCascade, SettleOnSlowPolesAtHighRate) {
  // The actuator model at 10 kHz: the first samples match the DC gain to 1e-5. Over time the
  // float recursion drifts to its own fixed point: state rounding (~9 u |y| per sample) is
  // amplified at DC by 1/q_dc = 1.7e5, bounding the drift by ~9 u / q_dc = 9e-2; it is
  // measured at about 2e-3.
  const BiquadCascade q = design_ok(make_tf({-5.014, 578.0}, {1.0, 35.59, 604.0}), 10000.0);
  const double expected = 578.0 / 604.0;
  BiquadState state;
  biquad_cascade_settle(q, state, 1.0f);
  double y = 0.0;
  for (int k = 0; k < 20000; ++k) {
    y = static_cast<double>(biquad_cascade_step(q, state, 1.0f));
    if (k < 10) {
      ASSERT_NEAR(y, expected, 1e-5 * expected) << "sample " << k;
    }
  }
  const double q_dc = 1.0 + static_cast<double>(q.section[0].a1) +
                      static_cast<double>(q.section[0].a2);
  EXPECT_NEAR(y, expected, 9.0 * std::ldexp(1.0, -24) / q_dc * expected);
}

TEST(BiquadCascade, SettleOnHighPassGivesZero) {
  const BiquadCascade q = design_ok(make_tf({1.0, 0.0}, {1.0, 10.0}), 1000.0);
  BiquadState state;
  biquad_cascade_settle(q, state, 2.0f);
  for (int k = 0; k < 100; ++k) {
    EXPECT_NEAR(static_cast<double>(biquad_cascade_step(q, state, 2.0f)), 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace jtf
