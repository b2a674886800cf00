#include "sim/state_space.hpp"

#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <unsupported/Eigen/Polynomials>

namespace jtf::sim {
namespace {

std::vector<double> strip_leading_zeros(const std::vector<double>& p) {
  std::size_t i = 0;
  while (i + 1 < p.size() && p[i] == 0.0) ++i;
  return {p.begin() + static_cast<std::ptrdiff_t>(i), p.end()};
}

}  // namespace

StateSpace realise(const std::vector<double>& num_in, const std::vector<double>& den_in) {
  if (num_in.empty() || den_in.empty()) throw std::invalid_argument("empty polynomial");
  const std::vector<double> den = strip_leading_zeros(den_in);
  const std::vector<double> num = strip_leading_zeros(num_in);
  if (den[0] == 0.0) throw std::invalid_argument("denominator is zero");
  if (num.size() > den.size()) throw std::invalid_argument("improper transfer function");
  const int n = static_cast<int>(den.size()) - 1;

  // Monic den: s^n + a1 s^(n-1) + ... + an; num padded to length n + 1.
  std::vector<double> a(den.size()), b(den.size(), 0.0);
  for (std::size_t i = 0; i < den.size(); ++i) a[i] = den[i] / den[0];
  for (std::size_t i = 0; i < num.size(); ++i) b[den.size() - num.size() + i] = num[i] / den[0];

  StateSpace ss;
  ss.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  ss.A = Eigen::MatrixXd::Zero(n, n);
  ss.B = Eigen::MatrixXd::Zero(n, 1);
  ss.C = Eigen::MatrixXd::Zero(1, n);
  if (n == 0) return ss;
  // States x1..xn with x1' = x2, ..., xn' = -an x1 - ... - a1 xn + u; y = sum c_i x_i + D u.
  for (int i = 0; i + 1 < n; ++i) ss.A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) ss.A(n - 1, j) = -a[static_cast<std::size_t>(n - j)];
  ss.B(n - 1, 0) = 1.0;
  for (int j = 0; j < n; ++j) {
    const std::size_t k = static_cast<std::size_t>(n - j);  // coefficient of s^j
    ss.C(0, j) = b[k] - a[k] * b[0];
  }
  return ss;
}

bool is_hurwitz(const std::vector<double>& den_in) {
  const std::vector<double> den = strip_leading_zeros(den_in);
  if (den.empty() || den[0] == 0.0) return false;
  if (den.size() == 1) return true;
  // Eigen's solver wants lowest power first.
  Eigen::VectorXd coeffs(static_cast<Eigen::Index>(den.size()));
  for (std::size_t i = 0; i < den.size(); ++i)
    coeffs(static_cast<Eigen::Index>(i)) = den[den.size() - 1 - i];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(coeffs);
  for (Eigen::Index i = 0; i < solver.roots().size(); ++i)
    if (!(solver.roots()(i).real() < 0.0)) return false;
  return true;
}

Discrete discretise_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * h;
  M.topRightCorner(n, m) = B * h;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

}  // namespace jtf::sim
