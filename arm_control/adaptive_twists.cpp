#include "arm_control/adaptive_twists.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jtf::arm_control {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Factor = CouplingTerm::Factor;

// Rx(a) = A_one + cos a A_cos + sin a A_sin.
Mat3 twist_factor(Factor f) {
  Mat3 m = Mat3::Zero();
  switch (f) {
    case Factor::kOne: m(0, 0) = 1.0; break;
    case Factor::kCos: m(1, 1) = m(2, 2) = 1.0; break;
    case Factor::kSin:
      m(1, 2) = -1.0;
      m(2, 1) = 1.0;
      break;
  }
  return m;
}

Mat3 rot_z(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 m;
  m << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

Mat3 rot_z_derivative(double theta) {  // d Rz / d theta
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 m;
  m << -s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0;
  return m;
}

// z^T A_j Rz(theta_j+1) A_j+1 ... Rz(theta_i-1) A_i-1 z, with Rz(theta_k) replaced by its
// derivative when k == differentiate.
double chain(const CouplingTerm& t, const Vec& theta, int differentiate) {
  Vec3 x = Vec3::UnitZ();
  for (int k = t.row - 1; k >= t.col; --k) {
    x = twist_factor(t.factor[static_cast<std::size_t>(k)]) * x;
    if (k > t.col) x = (k == differentiate ? rot_z_derivative(theta(k)) : rot_z(theta(k))) * x;
  }
  return x.z();
}

}  // namespace

std::string CouplingTerm::name() const {
  std::string s;
  for (int k = col; k < row; ++k) {
    const Factor f = factor[static_cast<std::size_t>(k)];
    if (f == Factor::kOne) continue;
    s +=
        (s.empty() ? "" : " ") + std::string(f == Factor::kCos ? "c" : "s") + std::to_string(k + 1);
  }
  return s.empty() ? "1" : s;
}

int coupling_terms(int n, std::array<CouplingTerm, kMaxCouplingTerms>& terms) {
  if (n < 1 || n > kMaxTwistJoints) throw std::invalid_argument("twist adaptation: 1 to 3 joints");
  // Angles to tell the functions that vanish identically from the others.
  Vec probe[3] = {Vec(n), Vec(n), Vec(n)};
  for (int k = 0; k < n; ++k) {
    probe[0](k) = 0.3 + 0.7 * k;
    probe[1](k) = -1.1 + 0.4 * k;
    probe[2](k) = 2.2 - 0.9 * k;
  }
  int count = 0;
  for (int row = 1; row < n; ++row)
    for (int col = 0; col < row; ++col) {
      const int length = row - col;
      int combinations = 1;
      for (int k = 0; k < length; ++k) combinations *= 3;
      for (int c = 0; c < combinations; ++c) {
        CouplingTerm t;
        t.row = row;
        t.col = col;
        for (int k = 0, code = c; k < length; ++k, code /= 3)
          t.factor[static_cast<std::size_t>(col + k)] = static_cast<Factor>(code % 3);
        double largest = 0.0;
        for (const Vec& theta : probe) largest = std::max(largest, std::abs(chain(t, theta, -1)));
        if (largest < 1e-9) continue;
        if (count == kMaxCouplingTerms) throw std::logic_error("coupling_terms: too many terms");
        terms[static_cast<std::size_t>(count++)] = t;
      }
    }
  return count;
}

double coupling_coefficient(const CouplingTerm& t, const Vec& twist) {
  double p = 1.0;
  for (int k = t.col; k < t.row; ++k) switch (t.factor[static_cast<std::size_t>(k)]) {
      case Factor::kOne: break;
      case Factor::kCos: p *= std::cos(twist(k)); break;
      case Factor::kSin: p *= std::sin(twist(k)); break;
    }
  return p;
}

void coupling_function(const CouplingTerm& t, const Vec& theta, const Vec& theta_dot, double& f,
                       double& f_dot) {
  f = chain(t, theta, -1);
  f_dot = 0.0;
  for (int k = t.col + 1; k < t.row; ++k) f_dot += chain(t, theta, k) * theta_dot(k);
}

TwistLayout twist_layout(int n) {
  TwistLayout l;
  l.joints = n;
  l.terms = coupling_terms(n, l.term);
  int at = 0;
  for (int i = 0; i < n; ++i) {
    l.row_start[static_cast<std::size_t>(i)] = at;
    int size = kParamsPerJoint;
    for (int k = 0; k < l.terms; ++k)
      if (l.term[static_cast<std::size_t>(k)].row == i)
        l.term_in_row[static_cast<std::size_t>(k)] = size++;
    l.row_size[static_cast<std::size_t>(i)] = size;
    at += size;
  }
  for (int k = 0; k < l.terms; ++k) {
    l.pi_start[static_cast<std::size_t>(k)] = at;
    at += l.row_size[static_cast<std::size_t>(l.term[static_cast<std::size_t>(k)].row)];
  }
  l.p_start = at;
  l.size = at + l.terms;
  if (l.size > kMaxTwistParams) throw std::logic_error("twist_layout: too many parameters");
  return l;
}

TwistParams twist_parameters(const TwistLayout& l, const RotorModel& m, const Vec& alpha,
                             const Vec& beta) {
  TwistParams rho = TwistParams::Zero(l.size);
  for (int i = 0; i < l.joints; ++i) {
    const int at = l.row_start[static_cast<std::size_t>(i)];
    const double J = m.gear_ratio(i) * m.gear_ratio(i) * m.rotor_inertia_kgm2(i);
    rho(at + static_cast<int>(Param::kInertia)) = J;
    rho(at + static_cast<int>(Param::kViscous)) = m.viscous_Nms_per_rad(i);
    rho(at + static_cast<int>(Param::kCoulomb)) = m.coulomb_Nm(i);
    rho(at + static_cast<int>(Param::kAlpha)) = alpha(i);
    rho(at + static_cast<int>(Param::kBeta)) = beta(i);
  }
  for (int k = 0; k < l.terms; ++k) {
    const CouplingTerm& t = l.term[static_cast<std::size_t>(k)];
    const double p = coupling_coefficient(t, m.twist_rad);
    const int row_at = l.row_start[static_cast<std::size_t>(t.row)];
    const double J = m.gear_ratio(t.row) * m.gear_ratio(t.row) * m.rotor_inertia_kgm2(t.row);
    rho(row_at + l.term_in_row[static_cast<std::size_t>(k)]) = J * p / m.gear_ratio(t.row);
    rho(l.p_start + k) = p;
  }
  for (int k = 0; k < l.terms; ++k) {  // pi_l = p_l theta1 of its row
    const CouplingTerm& t = l.term[static_cast<std::size_t>(k)];
    const int size = l.row_size[static_cast<std::size_t>(t.row)];
    rho.segment(l.pi_start[static_cast<std::size_t>(k)], size) =
        rho(l.p_start + k) * rho.segment(l.row_start[static_cast<std::size_t>(t.row)], size);
  }
  return rho;
}

// Row i of the first-level regressor, and each term's f and f'.
struct AdaptiveJtfTwists::Rows {
  Eigen::Matrix<double, kMaxTwistJoints, kParamsPerJoint + kMaxCouplingTerms> phi;
  std::array<double, kMaxCouplingTerms> f{}, f_dot{};
};

AdaptiveJtfTwists::AdaptiveJtfTwists(const RotorModel& model, const AdaptiveGains& gains,
                                     const TwistParams& rho_hat0)
    : model_(model), gains_(gains), layout_(twist_layout(model.joints())), rho_hat_(rho_hat0) {
  if (rho_hat_.size() != layout_.size)
    throw std::invalid_argument("AdaptiveJtfTwists: rho_hat0 of the wrong size");
}

AdaptiveJtfTwists::Rows AdaptiveJtfTwists::rows(const ArmMeasurement& y, const Vec& v_dot,
                                                const Vec& v) const {
  Rows r;
  r.phi.setZero();
  const Vec sgn = coulomb_shape(y.theta_dot_rad_s, model_.coulomb_velocity_rad_s);
  for (int i = 0; i < layout_.joints; ++i)
    r.phi.row(i).head<kParamsPerJoint>() << v_dot(i), y.theta_dot_rad_s(i), sgn(i), y.tau_S_Nm(i),
        1.0;
  for (int k = 0; k < layout_.terms; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const CouplingTerm& t = layout_.term[ks];
    coupling_function(t, y.theta_rad, y.theta_dot_rad_s, r.f[ks], r.f_dot[ks]);
    r.phi(t.row, layout_.term_in_row[ks]) = r.f[ks] * v_dot(t.col) + r.f_dot[ks] * v(t.col);
  }
  return r;
}

Vec AdaptiveJtfTwists::regressor_times(const TwistParams& rho, const ArmMeasurement& y,
                                       const Vec& v_dot, const Vec& v) const {
  return regressor_times(rho, rows(y, v_dot, v));
}

Vec AdaptiveJtfTwists::regressor_times(const TwistParams& rho, const Rows& r) const {
  const int n = layout_.joints;
  Vec out(n);
  for (int i = 0; i < n; ++i) {
    const int size = layout_.row_size[static_cast<std::size_t>(i)];
    out(i) = r.phi.row(i).head(size).dot(
        rho.segment(layout_.row_start[static_cast<std::size_t>(i)], size));
  }
  for (int k = 0; k < layout_.terms; ++k) {  // D^T N^-1 w, term by term, on the products
    const auto ks = static_cast<std::size_t>(k);
    const CouplingTerm& t = layout_.term[ks];
    const int size = layout_.row_size[static_cast<std::size_t>(t.row)];
    out(t.col) += r.f[ks] / model_.gear_ratio(t.row) *
                  r.phi.row(t.row).head(size).dot(rho.segment(layout_.pi_start[ks], size));
  }
  return out;
}

TwistParams AdaptiveJtfTwists::gamma() const {
  const AdaptiveGains& g = gains_;
  const double base[kParamsPerJoint] = {g.gamma_inertia, g.gamma_viscous, g.gamma_coulomb,
                                        g.gamma_alpha, g.gamma_beta};
  TwistParams gamma(layout_.size);
  const auto fill_row = [&](int at, int row) {
    const int size = layout_.row_size[static_cast<std::size_t>(row)];
    for (int e = 0; e < size; ++e) gamma(at + e) = e < kParamsPerJoint ? base[e] : g.gamma_inertia;
  };
  for (int i = 0; i < layout_.joints; ++i)
    fill_row(layout_.row_start[static_cast<std::size_t>(i)], i);
  for (int k = 0; k < layout_.terms; ++k)
    fill_row(layout_.pi_start[static_cast<std::size_t>(k)],
             layout_.term[static_cast<std::size_t>(k)].row);
  for (int k = 0; k < layout_.terms; ++k) gamma(layout_.p_start + k) = g.gamma_twist;
  return gamma;
}

double AdaptiveJtfTwists::estimate(int joint, Param p) const {
  return rho_hat_(layout_.row_start[static_cast<std::size_t>(joint)] + static_cast<int>(p));
}

Vec AdaptiveJtfTwists::step(const ArmMeasurement& y, const ArmReference& ref, double dt_s) {
  const int n = layout_.joints;
  // eq. 16
  const Vec e = y.theta_rad - ref.theta_rad;
  const Vec v = ref.theta_dot_rad_s - gains_.Lambda_per_s * e;
  const Vec v_dot =
      ref.theta_ddot_rad_s2 - gains_.Lambda_per_s * (y.theta_dot_rad_s - ref.theta_dot_rad_s);
  const Vec s = y.theta_dot_rad_s - v;
  const Rows r = rows(y, v_dot, v);
  // eq. 15: T_hat^T tau_M = Y_s rho_hat_s - L s, T_hat^T unit upper triangular.
  Mat T_hat = Mat::Identity(n, n);
  for (int k = 0; k < layout_.terms; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const CouplingTerm& t = layout_.term[ks];
    T_hat(t.row, t.col) += rho_hat_(layout_.p_start + k) * r.f[ks] / model_.gear_ratio(t.row);
  }
  const Vec rhs = regressor_times(rho_hat_, r) - gains_.L_Nms_per_rad * s;
  const Vec tau_M = T_hat.transpose().triangularView<Eigen::UnitUpper>().solve(rhs);
  // eq. 17 with Y = [Y_s, -Y_t]: theta1_i' = -Gamma phi_i s_i, pi_l' = -Gamma (f_l / n) phi_i_l
  // s_j_l, p_l' = +Gamma f_l tau_M,i_l s_j_l / n.
  const TwistParams g = gamma();
  for (int i = 0; i < n; ++i) {
    const int at = layout_.row_start[static_cast<std::size_t>(i)];
    const int size = layout_.row_size[static_cast<std::size_t>(i)];
    for (int c = 0; c < size; ++c) rho_hat_(at + c) -= dt_s * g(at + c) * r.phi(i, c) * s(i);
  }
  for (int k = 0; k < layout_.terms; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const CouplingTerm& t = layout_.term[ks];
    const double scale = r.f[ks] / model_.gear_ratio(t.row);
    const int at = layout_.pi_start[ks];
    const int size = layout_.row_size[static_cast<std::size_t>(t.row)];
    for (int c = 0; c < size; ++c)
      rho_hat_(at + c) -= dt_s * g(at + c) * scale * r.phi(t.row, c) * s(t.col);
    const int p = layout_.p_start + k;
    rho_hat_(p) += dt_s * g(p) * scale * tau_M(t.row) * s(t.col);
    rho_hat_(p) = std::clamp(rho_hat_(p), -1.0, 1.0);
  }
  if (gains_.projection)
    for (int i = 0; i < n; ++i) {
      double& alpha_hat = rho_hat_(layout_.row_start[static_cast<std::size_t>(i)] +
                                   static_cast<int>(Param::kAlpha));
      alpha_hat = std::clamp(alpha_hat, -gains_.alpha_bar, gains_.alpha_bar);
    }
  return tau_M;
}

}  // namespace jtf::arm_control
