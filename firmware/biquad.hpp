// Discrete filters for the servo core: a cascade of second-order sections in delta-operator
// form (transposed, accumulator states), and its design from a continuous transfer function
// num(s)/den(s) by the Tustin (bilinear) transform with optional pre-warping. Used for the JTF
// filter Q(s) of eq. 26.
//
// Why the delta operator (Middleton & Goodwin): at the servo rate slow poles sit next to z = 1,
// where float z-domain coefficients a1 ~ -2, a2 ~ 1 cannot hold 1 + a1 + a2 (the section's DC
// denominator, ~ (w T)^2) to better than 2^-25 absolute, and where the states' rounding is
// amplified by ~ 1/(1 - |p|). In delta form the small quantities are the coefficients
// themselves, each rounded to float with full relative precision.
//
// Runtime (biquad_cascade_step) is float, bounded, allocation-free. The design step runs once
// when a configuration is loaded (never in the tick); it factors the polynomials in double.
#pragma once

#include <algorithm>
#include <complex>
#include <cstdint>

namespace jtf {

inline constexpr int kMaxFilterOrder = 8;                // order of num(s) and den(s)
inline constexpr int kMaxBiquads = kMaxFilterOrder / 2;  // sections in a cascade

// One section in delta form. With d = z - 1 (d^-1 = 1 / (z - 1) is an accumulator):
//   H = (b0 + B1 d^-1 + B2 d^-2) / (1 + A1 d^-1 + A2 d^-2).
// Against the z form (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2):
//   second order: A1 = 2 + a1, A2 = 1 + a1 + a2, B1 = 2 b0 + b1, B2 = b0 + b1 + b2
//                 (back: a1 = A1 - 2, a2 = A2 - A1 + 1, b1 = B1 - 2 b0, b2 = B2 - B1 + b0);
//   first order (A2 = B2 = 0): A1 = 1 + a1, B1 = b0 + b1 (back: a1 = A1 - 1, b1 = B1 - b0).
// The runtime (transposed structure, states s1, s2):
//   y = b0 x + s1;  s1 += B1 x - A1 y + s2;  s2 += B2 x - A2 y.
// Steady state for a constant x: y = (B2 / A2) x (second order), (B1 / A1) x (first order).
// A section is first order exactly when A2 == 0 and B2 == 0 (s2 then stays 0).
// Default: the identity, the z form's b0 = 1 (first order, pole and zero at z = 1 - A1 = 0).
struct Biquad {
  float b0 = 1.0f, B1 = 1.0f, B2 = 0.0f, A1 = 1.0f, A2 = 0.0f;
};

// The delta-form section of a z-form one, converted in double then rounded to float. A section
// with b2 == 0 and a2 == 0 becomes a first-order section. (Coefficients that are already float
// z-form values carry their own 2^-25 error on 1 + a1 + a2: design in delta form when possible.)
Biquad biquad_from_z(double b0, double b1, double b2, double a1, double a2);

// True when every pole of the section is strictly inside the unit circle, decided on the delta
// coefficients themselves (in double, never through z-form a1, a2). See biquad.cpp.
bool biquad_is_stable(const Biquad& section);

// y = gain * section[count-1](... section[0](x)). count == 0 is a pure gain:
// gain 0 is "Q = 0" (no JTF), gain 1 is "Q = 1".
struct BiquadCascade {
  Biquad section[kMaxBiquads] = {};
  int count = 0;
  float gain = 0.0f;
};

// The two accumulator states of each section (delta form, see Biquad), each with its
// compensation: c1, c2 hold what a float accumulator could not take of its last increment
// (Kahan's compensated summation), so s + c is the accumulator to ~ u^2 of its size. Without
// them an increment A2 (y* - y) below half an ulp of s2 is lost: a slow section then stops
// short of its fixed point by ~ u A1 / A2 (the dead band, 1.7e-3 of the DC gain measured for a
// designed Q with a 0.08 rad/s pole at 10 kHz); with them it stops within a few u.
struct BiquadState {
  float s1[kMaxBiquads] = {};
  float s2[kMaxBiquads] = {};
  float c1[kMaxBiquads] = {};
  float c2[kMaxBiquads] = {};
};

// acc += increment, compensated: carry holds the part of the previous increments the float
// accumulator lost (Fast2Sum: exact when |acc| >= |increment|, which holds for an accumulator
// near its fixed point; in a transient the carry is merely approximate).
inline void compensated_add(float& acc, float& carry, float increment) {
  const float corrected = increment + carry;
  const float sum = acc + corrected;
  carry = corrected - (sum - acc);
  acc = sum;
}

// One sample through the cascade. Bounded: at most kMaxBiquads sections. Inline: a step of
// the servo tick (servo_tick.cpp).
inline float biquad_cascade_step(const BiquadCascade& filter, BiquadState& state, float x) {
  float signal = x;
  const int count = std::clamp(filter.count, 0, kMaxBiquads);
  for (int i = 0; i < count; ++i) {  // delta form, transposed
    const Biquad& q = filter.section[i];
    const float y = q.b0 * signal + state.s1[i] + state.c1[i];  // s1 with its carry
    // s1 += B1 x - A1 y + s2 (s2 before its update, with its carry); s2 += B2 x - A2 y.
    compensated_add(state.s1[i], state.c1[i],
                    (q.B1 * signal - q.A1 * y + state.s2[i]) + state.c2[i]);
    compensated_add(state.s2[i], state.c2[i], q.B2 * signal - q.A2 * y);
    signal = y;
  }
  return filter.gain * signal;  // gain at the output
}

// Sets the state to the steady state reached for a constant input x (no transient when the
// filter is switched in on a signal that is already at x).
void biquad_cascade_settle(const BiquadCascade& filter, BiquadState& state, float x);

// Frequency response of the cascade at z = exp(j w / rate_Hz), evaluated in double on the float
// coefficients (what the runtime realises).
std::complex<double> biquad_cascade_response(const BiquadCascade& filter, double w_rad_s,
                                             double rate_Hz);

// A continuous transfer function num(s)/den(s); coefficients highest power first.
struct ContinuousTf {
  double num[kMaxFilterOrder + 1] = {};
  int num_len = 0;
  double den[kMaxFilterOrder + 1] = {};
  int den_len = 0;
};

// Builds a ContinuousTf from coefficient lists (returns false when a list is longer than
// kMaxFilterOrder + 1; nothing else is checked here).
bool make_continuous_tf(const double* num, int num_len, const double* den, int den_len,
                        ContinuousTf& out);

std::complex<double> continuous_response(const ContinuousTf& tf, std::complex<double> s);

enum class FilterDesignError : std::uint8_t {
  kOk = 0,
  kEmpty,              // num or den has no coefficient
  kNotFinite,          // a NaN or Inf coefficient
  kLeadingZero,        // den's leading coefficient is zero (or den is identically zero)
  kImproper,           // degree of num > degree of den
  kTooHighOrder,       // degree above kMaxFilterOrder
  kUnstable,           // a pole with real part >= 0 (Q must be stable)
  kBadRate,            // sample rate not finite or <= 0
  kBadPrewarp,         // pre-warp frequency negative, not finite, or >= Nyquist
  kRootFindingFailed,  // the polynomial roots did not converge
};

const char* to_string(FilterDesignError error);

// Tustin transform of tf at rate_Hz into a biquad cascade. prewarp_rad_s == 0 uses the plain
// bilinear map s = 2 rate (z-1)/(z+1); otherwise s = w_p / tan(w_p / (2 rate)) (z-1)/(z+1), so
// the discrete response equals the continuous one exactly at w_p. Poles and zeros are
// factored in the s-plane (companion-matrix eigenvalues), paired into second-order sections
// (complex pairs together, real roots two by two), and each section is mapped on its own,
// directly to delta form in double, then rounded to float. The discrete DC gain equals the
// continuous one (the overall gain is re-normalised on the float coefficients).
// On error `out` is left unchanged.
FilterDesignError tustin_design(const ContinuousTf& tf, double rate_Hz, double prewarp_rad_s,
                                BiquadCascade& out);

}  // namespace jtf
