#include "theory/exact_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "theory/parallel.hpp"

namespace sheardem::theory {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Decomposition {
  std::array<cplx, 4> lambda;
  Mat4 right;  // unit columns, Eigen's order
};

Decomposition decompose(const Mat4& L) {
  Eigen::ComplexEigenSolver<Mat4> s(L);
  Decomposition d;
  for (int j = 0; j < 4; ++j) {
    d.lambda[j] = s.eigenvalues()(j);
    d.right.col(j) = s.eigenvectors().col(j).normalized();
  }
  return d;
}

// Columns in the coordinates of the paper basis (D6), each of unit norm.
Mat4 paper_coordinates(const Coefficients& c, double kx, double ky, const Mat4& V) {
  Mat4 W = psi0_inv(c, kx, ky) * V;
  for (int j = 0; j < 4; ++j) W.col(j).normalize();
  return W;
}

// The permutation perm[l] = column maximising sum_l score(l, perm[l]).
template <class Score>
std::array<int, 4> best_permutation(Score score) {
  std::array<int, 4> perm{0, 1, 2, 3}, best = perm;
  double best_value = -std::numeric_limits<double>::infinity();
  do {
    double v = 0;
    for (int l = 0; l < 4; ++l) v += score(l, perm[l]);
    if (v > best_value) best_value = v, best = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

LabelledModes labelled(const Coefficients& c, double kx, double ky, const Decomposition& d,
                       const std::array<int, 4>& perm) {
  LabelledModes m;
  for (int l = 0; l < 4; ++l) {
    m.lambda[l] = d.lambda[perm[l]];
    m.right.col(l) = to_paper_gauge(c, kx, ky, d.right.col(perm[l]), l);
  }
  return m;
}

// Labels of d at k matched to the labelled paper coordinates W_prev by overlap.
LabelledModes match(const Coefficients& c, double kx, double ky, const Decomposition& d,
                    const Mat4& W_prev) {
  const Mat4 W = paper_coordinates(c, kx, ky, d.right);
  const Mat4 O = (W_prev.adjoint() * W).cwiseAbs().cast<cplx>();
  return labelled(c, kx, ky, d, best_permutation([&](int l, int j) { return O(l, j).real(); }));
}

bool has_complex_pair(const Coefficients& c, double k) {
  const Eigen::Matrix4d L0 = L0_matrix(c, k, 0).real();
  Eigen::EigenSolver<Eigen::Matrix4d> s(L0, false);
  for (int j = 0; j < 4; ++j)
    if (s.eigenvalues()(j).imag() != 0.0) return true;
  return false;
}

}  // namespace

Mat4 operator_matrix(Operator op, const Coefficients& c, double kx, double ky) {
  switch (op) {
    case Operator::full: return hydro_matrix(c, kx, ky);
    case Operator::L0L1: return L0_matrix(c, kx, ky) + c.eps * L1_matrix(c, kx, ky);
    case Operator::L0: return L0_matrix(c, kx, ky);
  }
  return Mat4::Zero();
}

const char* name_of(Operator op) {
  switch (op) {
    case Operator::full: return "L (B19), omega block included";
    case Operator::L0L1: return "L0 + eps L1 (B27, B28)";
    case Operator::L0: return "L0 (B27)";
  }
  return "?";
}

std::array<double, 4> LabelledModes::E() const {
  std::array<double, 4> e{};
  for (int l = 0; l < 4; ++l) e[l] = std::norm(right(2, l)) + std::norm(right(3, l));
  return e;
}

Vec4 to_paper_gauge(const Coefficients& c, double kx, double ky, const Vec4& v, int l) {
  const cplx w = psi0_inv(c, kx, ky).row(l) * v;
  return v / w;
}

LabelledModes modes_by_paper_basis(Operator op, const Coefficients& c, double kx, double ky) {
  const Decomposition d = decompose(operator_matrix(op, c, kx, ky));
  const Mat4 W = paper_coordinates(c, kx, ky, d.right);
  return labelled(c, kx, ky, d, best_permutation([&](int l, int j) {
                    return std::log(std::abs(W(l, j)) + 1e-300);
                  }));
}

LabelledModes continue_modes(Operator op, const Coefficients& c, const LabelledModes& from,
                             double kx_from, double ky_from, double kx, double ky, int substeps) {
  Mat4 W = paper_coordinates(c, kx_from, ky_from, from.right);
  LabelledModes m = from;
  for (int s = 1; s <= substeps; ++s) {
    const double t = static_cast<double>(s) / substeps;
    const double qx = kx_from + t * (kx - kx_from), qy = ky_from + t * (ky - ky_from);
    m = match(c, qx, qy, decompose(operator_matrix(op, c, qx, qy)), W);
    W = paper_coordinates(c, qx, qy, m.right);
  }
  return m;
}

std::vector<LabelledModes> grid_modes(Operator op, const Coefficients& c, double dk, int n,
                                      int substeps) {
  const int side = 2 * n + 1;
  std::vector<LabelledModes> out(static_cast<std::size_t>(side) * side);
  auto at = [&](int nx, int ny) -> LabelledModes& {
    return out[static_cast<std::size_t>(ny + n) * side + (nx + n)];
  };
  auto sgn = [](int v) { return (v > 0) - (v < 0); };
  for (int r = 1; r <= n; ++r) {
    std::vector<std::array<int, 2>> ring;
    for (int ny = -r; ny <= r; ++ny)
      for (int nx = -r; nx <= r; ++nx)
        if (std::max(std::abs(nx), std::abs(ny)) == r) ring.push_back({nx, ny});
    parallel_for(ring.size(), [&](std::size_t i) {
      const int nx = ring[i][0], ny = ring[i][1];
      if (r == 1) {
        at(nx, ny) = modes_by_paper_basis(op, c, dk * nx, dk * ny);
        return;
      }
      const int px = nx - sgn(nx) * (std::abs(nx) == r ? 1 : 0);
      const int py = ny - sgn(ny) * (std::abs(ny) == r ? 1 : 0);
      at(nx, ny) = continue_modes(op, c, at(px, py), dk * px, dk * py, dk * nx, dk * ny, substeps);
    });
  }
  return out;
}

FirstOrder first_order_exact_L0(const Coefficients& c, double kx, double ky,
                                const LabelledModes& l0, bool with_advection, double h_rel) {
  const Mat4& P0 = l0.right;
  Mat4 pi_rhs = L1_matrix(c, kx, ky) * P0;
  if (with_advection) {
    const double h = h_rel * std::hypot(kx, ky);
    const Mat4 plus = continue_modes(Operator::L0, c, l0, kx, ky, kx, ky + h, 1).right;
    const Mat4 minus = continue_modes(Operator::L0, c, l0, kx, ky, kx, ky - h, 1).right;
    pi_rhs += kx * (plus - minus) / (2 * h);
  }
  const Mat4 pi = P0.inverse() * pi_rhs;  // (D7) on Phi0
  FirstOrder f;
  for (int n = 0; n < 4; ++n)
    for (int l = 0; l < 4; ++l)
      if (n != l) f.eps_a(n, l) = c.eps * pi(n, l) / (l0.lambda[l] - l0.lambda[n]);  // (B36)
  const Mat4 psi = P0 + P0 * f.eps_a;  // (B25), (B34)
  for (int l = 0; l < 4; ++l) {
    f.modes.lambda[l] = l0.lambda[l] + c.eps * pi(l, l);  // (B33)
    f.modes.right.col(l) = to_paper_gauge(c, kx, ky, psi.col(l), l);
  }
  return f;
}

double continuity_residual(const Coefficients& c, double kx, double ky, cplx lambda, const Vec4& v) {
  const cplx lhs = lambda * v(0), rhs = c.phi0 * (kx * v(2) + ky * v(3));  // row 1 of (B19)
  const double scale = std::abs(lhs) + c.phi0 * std::hypot(kx, ky) * v.tail<2>().norm();
  return scale > 0 ? std::abs(lhs - rhs) / scale : 0.0;
}

double k_exceptional_closed_form(const Coefficients& c) {
  const double J = c.J(), A = c.A(), f = c.phi0;
  const double den = (f * A - f * f * c.kappa0 * c.p_phi / (J * J)) * (c.eta0 - f * A);
  return den > 0 ? J / std::sqrt(den) : kNaN;
}

double k_exceptional_numerical(const Coefficients& c, double k_max) {
  double lo = k_max * 1e-6;
  if (!has_complex_pair(c, lo)) return kNaN;
  double hi = lo;
  while (has_complex_pair(c, hi)) {
    lo = hi;
    hi *= 1.02;
    if (hi > k_max) return kNaN;
  }
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (has_complex_pair(c, mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double P_coefficient(const Coefficients& c) { return c.p_theta * c.eta_phi - c.p_phi * c.eta_theta; }

}  // namespace sheardem::theory
