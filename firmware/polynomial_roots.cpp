// Degree 1 and 2 in closed form; degree 3..8 as the eigenvalues of the companion matrix of the
// polynomial in t = s / sigma (sigma a power of two near the roots' geometric mean, so the
// scaling is exact), by the real Francis double-shift QR iteration on that upper-Hessenberg
// matrix (Golub & Van Loan, Matrix Computations, alg. 7.5.1-7.5.2), then a few Newton steps on
// the unscaled polynomial. Real arithmetic keeps the structure: a real root comes out of a 1x1
// block exactly real, a complex pair out of a 2x2 block exactly conjugate, so the factors are
// those of a polynomial near the given one even where a repeated root itself is ill-conditioned.
// It replaces Eigen's EigenSolver, whose temporaries reach the heap. Every loop is bounded.
#include "firmware/polynomial_roots.hpp"

#include <algorithm>
#include <cmath>

namespace jtf {
namespace {

using Complex = std::complex<double>;

constexpr int kIterationsPerRoot = 30;   // Francis steps before giving up (typically 2-4)
constexpr int kNewtonPolishSteps = 4;    // per root, on the unscaled polynomial
constexpr double kEpsilon = 0x1p-52;     // double's machine epsilon
constexpr double kClusterRadius = 1e-3;  // roots closer than this (relative) form a cluster

// Newton steps on the unscaled polynomial, each kept only if it reduces |p(root)|.
Complex polish(const double* c, int degree, Complex root) {
  for (int step = 0; step < kNewtonPolishSteps; ++step) {
    Complex slope;
    const Complex value = evaluate_polynomial(c, degree + 1, root, &slope);
    if (value == 0.0 || slope == 0.0) break;
    const Complex next = root - value / slope;
    if (!(std::norm(evaluate_polynomial(c, degree + 1, next)) < std::norm(value))) break;
    root = next;
  }
  return root;
}

using Matrix = double[kMaxFilterOrder][kMaxFilterOrder];

// The eigenvalues of the 2x2 block [a b; c d]: two real ones or a conjugate pair.
void block_eigenvalues(double a, double b, double c, double d, Complex& first, Complex& second) {
  const double p = 0.5 * (a - d), q = p * p + b * c;
  if (q >= 0.0) {  // real: d + p +- sqrt(q), the second from the product (no cancellation)
    const double z = p + std::copysign(std::sqrt(q), p);
    first = d + z;
    second = z != 0.0 ? d - b * c / z : d + z;
  } else {
    const double root = std::sqrt(-q);
    first = Complex(d + p, root);
    second = Complex(d + p, -root);
  }
}

// Householder reflector P = I - beta v v^T with P [x, y, z]^T = (alpha, 0, 0) (z = 0 for size 2).
struct Reflector {
  double v[3] = {};
  double beta = 0.0;  // 0: the identity
};
Reflector reflector(double x, double y, double z) {
  Reflector r;
  const double norm = std::sqrt(x * x + y * y + z * z);
  if (norm == 0.0) return r;
  const double alpha = x > 0.0 ? -norm : norm;
  r.v[0] = x - alpha;
  r.v[1] = y;
  r.v[2] = z;
  r.beta = 2.0 / (r.v[0] * r.v[0] + y * y + z * z);
  return r;
}

// H <- P H P on rows/columns k..k+size-1, within the active window [low, high].
void reflect(Matrix& h, const Reflector& r, int k, int size, int low, int high) {
  if (r.beta == 0.0) return;
  for (int j = std::max(low, k - 1); j <= high; ++j) {
    double w = 0.0;
    for (int i = 0; i < size; ++i) w += r.v[i] * h[k + i][j];
    for (int i = 0; i < size; ++i) h[k + i][j] -= r.beta * w * r.v[i];
  }
  for (int i = low; i <= std::min(k + size, high); ++i) {
    double w = 0.0;
    for (int j = 0; j < size; ++j) w += h[i][k + j] * r.v[j];
    for (int j = 0; j < size; ++j) h[i][k + j] -= r.beta * w * r.v[j];
  }
}

// One Francis double-shift step on the unreduced window [low, high] (high - low >= 2). The
// shifts are the eigenvalues of the trailing 2x2 block; `exceptional` replaces them by an ad-hoc
// pair (after 10 and 20 fruitless steps) to break a cycle.
void francis_step(Matrix& h, int low, int high, bool exceptional) {
  double s = h[high - 1][high - 1] + h[high][high];
  double t = h[high - 1][high - 1] * h[high][high] - h[high - 1][high] * h[high][high - 1];
  if (exceptional) {
    const double e = std::fabs(h[high][high - 1]) + std::fabs(h[high - 1][high - 2]);
    s = 1.5 * e;
    t = e * e;
  }
  // First column of (H - l1)(H - l2) = H^2 - s H + t I, three non-zero entries.
  double x = h[low][low] * h[low][low] + h[low][low + 1] * h[low + 1][low] - s * h[low][low] + t;
  double y = h[low + 1][low] * (h[low][low] + h[low + 1][low + 1] - s);
  double z = h[low + 1][low] * h[low + 2][low + 1];
  for (int k = low; k <= high - 2; ++k) {  // chase the bulge down the subdiagonal
    reflect(h, reflector(x, y, z), k, 3, low, high);
    x = h[k + 1][k];
    y = h[k + 2][k];
    if (k < high - 2) z = h[k + 3][k];
  }
  reflect(h, reflector(x, y, 0.0), high - 1, 2, low, high);
}

// The n eigenvalues of the upper-Hessenberg h (destroyed) into lambda[].
bool hessenberg_eigenvalues(Matrix& h, int n, Complex* lambda) {
  int high = n - 1, steps = 0;
  while (high >= 0) {
    int low = high;  // deflate: the lowest row of the trailing unreduced window
    for (; low > 0; --low) {
      const double scale = std::fabs(h[low - 1][low - 1]) + std::fabs(h[low][low]);
      if (std::fabs(h[low][low - 1]) <= kEpsilon * scale) {
        h[low][low - 1] = 0.0;
        break;
      }
    }
    if (low == high) {  // a 1x1 block: a real eigenvalue
      lambda[high] = h[high][high];
      high -= 1;
      steps = 0;
    } else if (low == high - 1) {  // a 2x2 block
      block_eigenvalues(h[low][low], h[low][high], h[high][low], h[high][high], lambda[low],
                        lambda[high]);
      high -= 2;
      steps = 0;
    } else {
      if (++steps > kIterationsPerRoot) return false;
      francis_step(h, low, high, steps == 10 || steps == 20);
    }
  }
  return true;
}

}  // namespace

Complex evaluate_polynomial(const double* c, int len, Complex s, Complex* derivative) {
  Complex value = 0.0, slope = 0.0;
  for (int k = 0; k < len; ++k) {
    slope = slope * s + value;
    value = value * s + c[k];
  }
  if (derivative != nullptr) *derivative = slope;
  return value;
}

bool find_polynomial_roots(const double* c, int degree, PolynomialRoots& roots) {
  if (degree == 0) return true;
  if (degree == 1) {
    roots.real[roots.real_count++] = -c[1] / c[0];
    return true;
  }
  if (degree == 2) {  // s^2 + b s + q
    const double b = c[1] / c[0], q = c[2] / c[0];
    const double discriminant = b * b - 4.0 * q;
    if (discriminant >= 0.0) {  // the larger root without cancellation, the other from q
      const double larger = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
      roots.real[roots.real_count++] = polish(c, 2, larger).real();
      roots.real[roots.real_count++] = polish(c, 2, q / larger).real();
    } else {
      roots.pair[roots.pair_count++] =
          polish(c, 2, Complex(-0.5 * b, 0.5 * std::sqrt(-discriminant)));
    }
    return true;
  }
  // t = s / sigma: a[k] = c[k] / (c[0] sigma^k), sigma = 2^e with |a[n]| near 1. The
  // companion matrix of t^n + a[1] t^(n-1) + ... + a[n]: -a[1..n] on the first row, ones below
  // the diagonal.
  int exponent = 0;
  std::frexp(c[degree] / c[0], &exponent);
  const int e = static_cast<int>(std::lround(static_cast<double>(exponent) / degree));
  Matrix h = {};
  for (int k = 1; k <= degree; ++k) {
    h[0][k - 1] = -std::ldexp(c[k] / c[0], -e * k);
    if (k < degree) h[k][k - 1] = 1.0;
  }
  Complex z[kMaxFilterOrder];
  if (!hessenberg_eigenvalues(h, degree, z)) return false;

  PolynomialRoots found;
  int lower_count = 0;
  for (int i = 0; i < degree; ++i) {
    const Complex root(std::ldexp(z[i].real(), e), std::ldexp(z[i].imag(), e));
    if (!std::isfinite(root.real()) || !std::isfinite(root.imag())) return false;
    // Newton steps sharpen an isolated root; on a cluster (a repeated root) they would move its
    // members apart independently and lose the factors' accuracy, so a root with another within
    // kClusterRadius of its size keeps the eigenvalue.
    bool isolated = true;
    for (int j = 0; j < degree; ++j)
      if (j != i && std::norm(z[j] - z[i]) <= kClusterRadius * kClusterRadius * std::norm(z[i]))
        isolated = false;
    const Complex sharp = isolated ? polish(c, degree, root) : root;
    if (root.imag() == 0.0) {  // from a 1x1 block, or a real pair of a 2x2 block
      found.real[found.real_count++] = sharp.real();
    } else if (root.imag() < 0.0) {
      ++lower_count;
    } else if (found.pair_count < kMaxBiquads) {
      found.pair[found.pair_count++] = sharp;
    } else {
      return false;
    }
  }
  if (lower_count != found.pair_count) return false;  // every pair seen from both sides
  for (int i = 0; i < found.real_count; ++i) roots.real[roots.real_count++] = found.real[i];
  for (int i = 0; i < found.pair_count; ++i) roots.pair[roots.pair_count++] = found.pair[i];
  return true;
}

}  // namespace jtf
