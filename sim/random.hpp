// Deterministic random numbers for the simulator: the same seed gives the same run on every
// machine (the engine is std::mt19937_64, fully specified, written out below; the Gaussian is
// our own Box-Muller).
#pragma once
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace jtf::sim {

// std::mt19937_64 (the standard's mersenne_twister_engine<uint_fast64_t, 64, 312, 156, 31,
// 0xb5026f5aa96619e9, 29, 0x5555555555555555, 17, 0x71d67fffeda60000, 37, 0xfff7eee000000000,
// 43, 6364136223846793005>) written out, so that a draw is inline rather than a library call
// and the state update has no branch on random bits: the same numbers for the same seed.
class Mt19937_64 {
 public:
  explicit Mt19937_64(std::uint64_t seed) {
    state_[0] = seed;
    for (std::size_t i = 1; i < kN; ++i)
      state_[i] = 6364136223846793005ull * (state_[i - 1] ^ (state_[i - 1] >> 62)) + i;
  }

  std::uint64_t operator()() {
    if (next_ == kN) twist();
    return tempered(state_[next_++]);
  }

  // The next n numbers, in order.
  void generate(std::uint64_t* out, std::size_t n) {
    while (n > 0) {
      if (next_ == kN) twist();
      const std::size_t m = n < kN - next_ ? n : kN - next_;
      for (std::size_t i = 0; i < m; ++i) out[i] = tempered(state_[next_ + i]);
      next_ += m;
      out += m;
      n -= m;
    }
  }

 private:
  static std::uint64_t tempered(std::uint64_t z) {
    z ^= (z >> 29) & 0x5555555555555555ull;
    z ^= (z << 17) & 0x71d67fffeda60000ull;
    z ^= (z << 37) & 0xfff7eee000000000ull;
    return z ^ (z >> 43);
  }

  static constexpr std::size_t kN = 312, kM = 156;
  static std::uint64_t twisted(std::uint64_t upper_from, std::uint64_t lower_from,
                               std::uint64_t from_m) {
    const std::uint64_t y = (upper_from & ~0x7fffffffull) | (lower_from & 0x7fffffffull);
    return from_m ^ (y >> 1) ^ ((0u - (y & 1u)) & 0xb5026f5aa96619e9ull);  // no branch
  }
  void twist() {
    std::size_t i = 0;
    for (; i < kN - kM; ++i) state_[i] = twisted(state_[i], state_[i + 1], state_[i + kM]);
    for (; i < kN - 1; ++i) state_[i] = twisted(state_[i], state_[i + 1], state_[i + kM - kN]);
    state_[kN - 1] = twisted(state_[kN - 1], state_[0], state_[kM - 1]);
    next_ = 0;
  }

  std::array<std::uint64_t, kN> state_{};
  std::size_t next_ = kN;
};

// The two standard normal deviates of one Box-Muller draw: gaussian() returns `first`, then
// `second`.
struct NormalPair {
  double first, second;
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform on (0, 1).
  double uniform() { return uniform_from(engine_()); }

  // Standard normal.
  double gaussian() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u_radius = uniform();
    const NormalPair pair = box_muller(u_radius, uniform());
    spare_ = pair.second;
    have_spare_ = true;
    return pair.first;
  }

  // The Box-Muller transform gaussian() applies to its two uniforms (radius first).
  static NormalPair box_muller(double u_radius, double u_angle) {
    const double radius = std::sqrt(-2.0 * std::log(u_radius));
    const double angle = 6.283185307179586 * u_angle;
    return {radius * std::cos(angle), radius * std::sin(angle)};
  }

  // box_muller() without the C library's log, sin and cos: branch-free polynomials, for callers
  // that need the deviates only to within kBoxMullerEstimateError (absolute) and recompute
  // box_muller() when that is not enough (Plant::sample_adc). In two halves, so that a batch
  // can run each over all its pairs: first = radius_estimate(u_radius) * cos_estimate,
  // second = radius_estimate(u_radius) * sin_estimate. For uniforms from uniform() ((k + 1/2)
  // 2^-53, 0 <= k < 2^53) the estimate is within 3e-10 of the exact transform: ln u by its atanh
  // series to s^11 (truncation < 1.3e-10 with |s| < 1/5, so < 1.7e-10 in the radius, which is
  // >= 0.76 wherever ln u has an absolute error); sin and cos of |r| <= pi/4 by Taylor series to
  // r^11 and r^12 (< 7e-12, times a radius < 8.7); roundings a few 1e-16. The C library is within
  // an ulp or two of the exact transform: the bound holds with a margin of more than 1000.
  static constexpr double kBoxMullerEstimateError = 0x1.0p-20;
  static NormalPair box_muller_estimate(double u_radius, double u_angle) {
    const double radius = radius_estimate(u_radius);
    const NormalPair direction = direction_estimate(u_angle);
    return {radius * direction.first, radius * direction.second};
  }
  // sqrt(-2 ln u): ln u = e ln 2 + ln m, m in [0.75, 1.5), ln m = 2 atanh(s), s = (m-1)/(m+1).
  // Bit operations rather than conversions or branches, so that a loop of them vectorises.
  static double radius_estimate(double u_radius) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(u_radius);
    const std::uint64_t upper_half = (bits >> 51) & 1u;  // mantissa >= 1.5: take m / 2
    const std::uint64_t m_bits = (bits & 0x000fffffffffffffull) | ((0x3ffull - upper_half) << 52);
    const double m = std::bit_cast<double>(m_bits);
    const std::uint64_t biased_e = (bits >> 52) + upper_half;  // < 2^11: exact as 2^52 + it
    const double e = std::bit_cast<double>(0x4330000000000000ull | biased_e) - (0x1p52 + 1023.0);
    const double s = (m - 1.0) / (m + 1.0);
    static constexpr double kAtanh[] = {1.0, 1.0 / 3, 1.0 / 5, 1.0 / 7, 1.0 / 9, 1.0 / 11};
    return std::sqrt(-2.0 * (e * 0.6931471805599453 + 2.0 * s * horner(s * s, kAtanh)));
  }
  // {cos, sin} of the angle 2 pi u: angle = k pi/2 + r, |r| <= pi/4; the quadrant k mod 4 read
  // from the bits of the rounded k, and applied by swapping and negating bit patterns.
  static NormalPair direction_estimate(double u_angle) {
    const double angle = 6.283185307179586 * u_angle;  // the exact path's angle, bit for bit
    const double rounded = angle * 0.6366197723675814 + 0x1.8p52;  // k in the low bits
    const std::uint64_t q = std::bit_cast<std::uint64_t>(rounded) & 3u;
    const double r = angle - (rounded - 0x1.8p52) * 1.5707963267948966, r2 = r * r;
    // Taylor coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!.
    static constexpr double kSin[] = {1.0,         -1.0 / 6,     1.0 / 120,
                                      -1.0 / 5040, 1.0 / 362880, -1.0 / 39916800};
    static constexpr double kCos[] = {1.0,         -1.0 / 2,       1.0 / 24,       -1.0 / 720,
                                      1.0 / 40320, -1.0 / 3628800, 1.0 / 479001600};
    const double sin_r = r * horner(r2, kSin), cos_r = horner(r2, kCos);
    // sin(k pi/2 + r) = s, c, -s, -c and cos(k pi/2 + r) = c, -s, -c, s for q = 0, 1, 2, 3.
    const auto s = std::bit_cast<std::uint64_t>(sin_r), c = std::bit_cast<std::uint64_t>(cos_r);
    const std::uint64_t swap = 0u - (q & 1u);  // all ones for odd q
    const std::uint64_t sin_sign = (q >> 1) << 63, cos_sign = (((q + 1u) >> 1) & 1u) << 63;
    return {std::bit_cast<double>(((c & ~swap) | (s & swap)) ^ cos_sign),
            std::bit_cast<double>(((s & ~swap) | (c & swap)) ^ sin_sign)};
  }

  // The next n values of uniform(), in order.
  void uniforms(double* out, std::size_t n) {
    std::uint64_t raw[64];
    while (n > 0) {
      const std::size_t m = n < 64 ? n : 64;
      engine_.generate(raw, m);
      for (std::size_t i = 0; i < m; ++i) out[i] = uniform_from(raw[i]);
      out += m;
      n -= m;
    }
  }

 private:
  // c[0] + x (c[1] + x (c[2] + ...)).
  template <std::size_t n>
  static double horner(double x, const double (&c)[n]) {
    double value = c[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) value = c[i] + x * value;
    return value;
  }

  // ((x >> 11) + 1/2) 2^-53, with x >> 11 < 2^53 converted exactly in two halves (no integer
  // conversion instruction, so that a loop of them vectorises).
  static double uniform_from(std::uint64_t x) {
    const std::uint64_t v = x >> 11;
    const double high = std::bit_cast<double>(0x4530000000000000ull | (v >> 32)) - 0x1p84;
    const double low = std::bit_cast<double>(0x4330000000000000ull | (v & 0xffffffffull)) - 0x1p52;
    return ((high + low) + 0.5) * 0x1.0p-53;
  }

  Mt19937_64 engine_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace jtf::sim
