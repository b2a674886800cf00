// Continuous transfer functions as state-space models, and their exact (zero-order-hold)
// discretisation by the matrix exponential.
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace jtf::sim {

struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
};

// Controllable canonical realisation of num(s)/den(s) (highest power first, proper).
// Throws std::invalid_argument for an improper or empty transfer function.
StateSpace realise(const std::vector<double>& num, const std::vector<double>& den);

// True when every root of den has a negative real part.
bool is_hurwitz(const std::vector<double>& den);

// x[k+1] = Ad x[k] + Bd u[k] for u held constant over h: exact for the linear part.
struct Discrete {
  Eigen::MatrixXd Ad, Bd;
};
Discrete discretise_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h);

}  // namespace jtf::sim
