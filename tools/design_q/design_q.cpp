#include "tools/design_q/design_q.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/constants.hpp"
#include "tools/design_q/weighted_norm.hpp"
#include "tools/lib/input_error.hpp"

namespace jtf::tools {
namespace {

double dB(std::complex<double> x) { return 20.0 * std::log10(std::abs(x)); }

BiquadCascade tustin(const TransferFunction& q, double rate_Hz) {
  ContinuousTf tf;
  if (!make_continuous_tf(q.num.data(), static_cast<int>(q.num.size()), q.den.data(),
                          static_cast<int>(q.den.size()), tf))
    throw InputError("H, W1, W2: Q(s) of order " + std::to_string(q.den.size() - 1) +
                     " exceeds the firmware's " + std::to_string(kMaxFilterOrder));
  BiquadCascade sos;
  const FilterDesignError error = tustin_design(tf, rate_Hz, 0.0, sos);
  if (error != FilterDesignError::kOk)
    throw InputError(std::string("rate_Hz: Tustin design of Q failed: ") + to_string(error));
  return sos;
}

}  // namespace

QDesign design_q(const DesignSpec& spec, const HinfOptions& options) {
  QDesign d;
  d.hinf = synthesise_q(spec.h, spec.w1, spec.w2, options);
  d.q = to_transfer_function(d.hinf.q);
  if (!is_stable(d.q.den)) throw std::runtime_error("design-q: the synthesised Q is unstable");
  d.poles = roots(d.q.den);
  d.zeros = roots(d.q.num);
  d.dc_gain = evaluate(d.q, 0.0).real();
  d.weighted_norm_grid = weighted_norm(spec.h, spec.w1, spec.w2, d.q);
  d.weighted_norm_q0 = weighted_norm(spec.h, spec.w1, spec.w2, {{0.0}, {1.0}});
  d.weighted_norm_q1 = weighted_norm(spec.h, spec.w1, spec.w2, {{1.0}, {1.0}});
  for (double w : spec.freqs_rad_s)
    d.chi.push_back({w, dB(chi(spec.h, d.q, w)), 0.0, dB(chi(spec.h, {{1.0}, {1.0}}, w))});
  d.sos = tustin(d.q, spec.rate_Hz);
  const double nyquist_rad_s = jtf::kPi * spec.rate_Hz;
  for (double w : spec.freqs_rad_s) {
    if (w >= nyquist_rad_s / 10.0) continue;
    const std::complex<double> continuous = evaluate(d.q, {0.0, w});
    const std::complex<double> discrete = biquad_cascade_response(d.sos, w, spec.rate_Hz);
    d.sos_max_error =
        std::max(d.sos_max_error, std::abs(discrete - continuous) / std::abs(continuous));
  }
  return d;
}

}  // namespace jtf::tools
