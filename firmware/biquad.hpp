// Discrete filters for the servo core: a cascade of biquads in transposed direct form II, and
// its design from a continuous transfer function num(s)/den(s) by the Tustin (bilinear)
// transform with optional pre-warping. Used for the JTF filter Q(s) of eq. 26.
//
// Runtime (biquad_cascade_step) is float, bounded, allocation-free. The design step runs once
// when a configuration is loaded (never in the tick); it factors the polynomials in double.
#pragma once

#include <complex>
#include <cstdint>

namespace jtf {

inline constexpr int kMaxFilterOrder = 8;                  // order of num(s) and den(s)
inline constexpr int kMaxBiquads = kMaxFilterOrder / 2;    // sections in a cascade

// One section: H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
// A first-order section has b2 = a2 = 0.
struct Biquad {
  float b0 = 1.0f, b1 = 0.0f, b2 = 0.0f, a1 = 0.0f, a2 = 0.0f;
};

// y = gain * section[count-1](... section[0](x)). count == 0 is a pure gain:
// gain 0 is "Q = 0" (no JTF), gain 1 is "Q = 1".
struct BiquadCascade {
  Biquad section[kMaxBiquads] = {};
  int count = 0;
  float gain = 0.0f;
};

// The two delay registers of each section (transposed direct form II).
struct BiquadState {
  float s1[kMaxBiquads] = {};
  float s2[kMaxBiquads] = {};
};

// One sample through the cascade. Bounded: at most kMaxBiquads sections.
float biquad_cascade_step(const BiquadCascade& filter, BiquadState& state, float x);

// Sets the state to the steady state reached for a constant input x (no transient when the
// filter is switched in on a signal that is already at x).
void biquad_cascade_settle(const BiquadCascade& filter, BiquadState& state, float x);

// Frequency response of the cascade at z = exp(j w / rate_Hz).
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
// (complex pairs together, real roots two by two), and each section is mapped on its own.
// The discrete DC gain equals the continuous one (the float coefficients are re-normalised).
// On error `out` is left unchanged.
FilterDesignError tustin_design(const ContinuousTf& tf, double rate_Hz, double prewarp_rad_s,
                                BiquadCascade& out);

}  // namespace jtf
