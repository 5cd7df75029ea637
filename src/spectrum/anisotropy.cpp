#include "spectrum/anisotropy.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace sheardem::spectrum {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinFactor = 0.05;  // 1 + A c kept above this

// The least-squares problem y_i = sum_r v_ir g_r + ln(1 + A_{q(i)} c_i): per bin up to four radial
// entries (column, value) and the index q of its angular parameter (columns n_radial + q).
struct Design {
  int n_radial = 0, n_angular = 0;
  std::vector<std::array<int, 4>> rcol;
  std::vector<std::array<double, 4>> rval;
  std::vector<int> nr, acol;
  std::vector<double> c, y;
  int params() const { return n_radial + n_angular; }
  std::size_t bins() const { return y.size(); }
};

struct Solution {
  Eigen::VectorXd p;
  Eigen::MatrixXd n_inv;  // (J^T J)^-1 at p
  double rss = 0;
  int dof = 0, iterations = 0;
  bool converged = false;
};

double model(const Design& d, const Eigen::VectorXd& p, std::size_t i) {
  double f = 0;
  for (int e = 0; e < d.nr[i]; ++e) f += d.rval[i][e] * p(d.rcol[i][e]);
  return f + std::log1p(p(d.n_radial + d.acol[i]) * d.c[i]);
}

double rss_of(const Design& d, const Eigen::VectorXd& p) {
  double s = 0;
  for (std::size_t i = 0; i < d.bins(); ++i) {
    const double r = d.y[i] - model(d, p, i);
    s += r * r;
  }
  return s;
}

bool feasible(const Design& d, const Eigen::VectorXd& p) {
  for (std::size_t i = 0; i < d.bins(); ++i)
    if (!(1.0 + p(d.n_radial + d.acol[i]) * d.c[i] > kMinFactor)) return false;
  return true;
}

// The Jacobian row of bin i (columns and values; the angular derivative c / (1 + A c)).
int jacobian_row(const Design& d, const Eigen::VectorXd& p, std::size_t i, std::array<int, 5>& col,
                 std::array<double, 5>& val) {
  int n = 0;
  for (int e = 0; e < d.nr[i]; ++e, ++n) {
    col[n] = d.rcol[i][e];
    val[n] = d.rval[i][e];
  }
  const int q = d.n_radial + d.acol[i];
  col[n] = q;
  val[n] = d.c[i] / (1.0 + p(q) * d.c[i]);
  return n + 1;
}

// J^T J and J^T r at p.
void normal_equations(const Design& d, const Eigen::VectorXd& p, Eigen::MatrixXd& N, Eigen::VectorXd& b) {
  const int P = d.params();
  N.setZero(P, P);
  b.setZero(P);
  std::array<int, 5> col{};
  std::array<double, 5> val{};
  for (std::size_t i = 0; i < d.bins(); ++i) {
    const int n = jacobian_row(d, p, i, col, val);
    const double r = d.y[i] - model(d, p, i);
    for (int u = 0; u < n; ++u) {
      b(col[u]) += val[u] * r;
      for (int v = 0; v < n; ++v) N(col[u], col[v]) += val[u] * val[v];
    }
  }
}

Solution gauss_newton(const Design& d, int max_iterations) {
  const int P = d.params();
  const int dof = int(d.bins()) - P;
  if (dof < 1)
    throw std::invalid_argument(
        fmt::format("anisotropy fit: {} bins for {} parameters (need more bins than parameters)", d.bins(), P));
  Solution s;
  s.dof = dof;
  Eigen::MatrixXd N;
  Eigen::VectorXd b;
  // Linear start: at A = 0 one Gauss-Newton step is the linear least-squares fit with a_j c;
  // A_j = a_j / (1 + a_j^2 / 4) (the cos 4t coefficient of ln(1 + A c) is ~ A (1 + A^2 / 4)).
  s.p = Eigen::VectorXd::Zero(P);
  normal_equations(d, s.p, N, b);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
  if (ldlt.info() != Eigen::Success) throw std::invalid_argument("anisotropy fit: singular normal equations");
  s.p = ldlt.solve(b);
  for (int q = d.n_radial; q < P; ++q) s.p(q) = std::clamp(s.p(q) / (1.0 + 0.25 * s.p(q) * s.p(q)), -0.9, 0.9);
  if (!feasible(d, s.p))
    for (int q = d.n_radial; q < P; ++q) s.p(q) = 0.0;
  double rss = rss_of(d, s.p);
  for (s.iterations = 0; s.iterations < max_iterations; ++s.iterations) {
    normal_equations(d, s.p, N, b);
    ldlt.compute(N);
    const Eigen::VectorXd step = ldlt.solve(b);
    double t = 1.0;
    bool taken = false;
    for (int h = 0; h < 50; ++h, t *= 0.5) {
      const Eigen::VectorXd q = s.p + t * step;
      if (!feasible(d, q)) continue;
      const double r2 = rss_of(d, q);
      if (r2 <= rss) {
        const double change = rss - r2;
        s.p = q;
        rss = r2;
        taken = true;
        if ((t * step).cwiseAbs().maxCoeff() < 1e-11 || change <= 1e-15 * std::max(rss, 1e-300)) s.converged = true;
        break;
      }
    }
    if (!taken) {  // no step lowers the residual: at the minimum to rounding
      s.converged = step.cwiseAbs().maxCoeff() < 1e-6;
      break;
    }
    if (s.converged) break;
  }
  normal_equations(d, s.p, N, b);
  ldlt.compute(N);
  s.n_inv = ldlt.solve(Eigen::MatrixXd::Identity(P, P));
  s.rss = rss;
  return s;
}

// Clamped cubic B-splines on [0, xmax] with n intervals: values of the (at most 4) non-zero
// functions at x and the index of the first.
struct Spline {
  double xmax = 1;
  int intervals = 1;
  std::vector<double> knots;  // 4 + (intervals - 1) + 4
  Spline(double xmax_, double h) : xmax(xmax_) {
    intervals = std::max(1, int(std::ceil(xmax / h - 1e-12)));
    for (int i = 0; i < 4; ++i) knots.push_back(0.0);
    for (int i = 1; i < intervals; ++i) knots.push_back(xmax * i / intervals);
    for (int i = 0; i < 4; ++i) knots.push_back(xmax);
  }
  int functions() const { return intervals + 3; }
  // Cox-de Boor on the interval holding x.
  int eval(double x, std::array<double, 4>& v) const {
    x = std::clamp(x, 0.0, xmax);
    int span = std::min(intervals - 1, int(x / xmax * intervals));  // interval index
    const int k = span + 3;                                         // knots[k] <= x < knots[k + 1]
    std::array<double, 4> left{}, right{};
    v[0] = 1.0;
    for (int j = 1; j <= 3; ++j) {
      left[j] = x - knots[k + 1 - j];
      right[j] = knots[k + j] - x;
      double saved = 0.0;
      for (int r = 0; r < j; ++r) {
        const double den = right[r + 1] + left[j - r];
        const double tmp = den != 0.0 ? v[r] / den : 0.0;
        v[r] = saved + right[r + 1] * tmp;
        saved = left[j - r] * tmp;
      }
      v[j] = saved;
    }
    return span;  // functions span .. span + 3
  }
};

void check_bin(const LatticeBin& b) {
  if (!(b.E > 0) || !std::isfinite(b.E))
    throw std::invalid_argument(fmt::format(
        "anisotropy fit: E = {} at lattice bin ({}, {}) (shell {}): every fitted bin needs a finite E > 0", b.E,
        b.nx, b.ny, b.shell));
}

}  // namespace

Index weighted_index(const AnisotropyFit& f, int first) { return shell_range_index(f, first, f.shells); }

Index shell_range_index(const AnisotropyFit& f, int first, int last) {
  const int J = f.shells;
  first = std::max(first, 1);
  last = std::min(last, J);
  if (first > last) return {kNaN, kNaN};
  std::vector<double> w(J, 0.0);
  double sw = 0;
  for (int j = first; j <= last; ++j) {
    const double c = f.cov_unit[std::size_t(j - 1) * J + (j - 1)];
    w[j - 1] = c > 0 ? 1.0 / c : 0.0;
    sw += w[j - 1];
  }
  if (!(sw > 0)) return {kNaN, kNaN};
  Index r;
  double var = 0;
  for (int j = 0; j < J; ++j) {
    w[j] /= sw;
    r.A += w[j] * f.A[j];
  }
  for (int j = 0; j < J; ++j)
    for (int k = 0; k < J; ++k) var += w[j] * w[k] * f.cov[std::size_t(j) * J + k];
  r.se = std::sqrt(std::max(0.0, var));
  return r;
}

AnisotropyFit fit_anisotropy(const LatticeMap& map, const FitOptions& o) {
  const int J = map.shells;
  if (J < 1) throw std::invalid_argument("anisotropy fit: the map holds no full shell");
  if (!(o.knot_spacing > 0)) throw std::invalid_argument("anisotropy fit: knot_spacing must be > 0");
  double xmax = std::log(J + 0.5);
  for (const auto& b : map.bins) {
    check_bin(b);
    xmax = std::max(xmax, 0.5 * std::log(b.nx * b.nx + b.ny * b.ny));
  }
  const Spline spline(xmax * (1 + 1e-12), o.knot_spacing);
  Design d;
  d.n_radial = spline.functions();
  d.n_angular = J;
  for (const auto& b : map.bins) {
    std::array<double, 4> v{};
    const int first = spline.eval(0.5 * std::log(b.nx * b.nx + b.ny * b.ny), v);
    d.rcol.push_back({first, first + 1, first + 2, first + 3});
    d.rval.push_back(v);
    d.nr.push_back(4);
    d.acol.push_back(b.shell - 1);
    d.c.push_back(cos4(b.nx, b.ny));
    d.y.push_back(std::log(b.E));
  }
  const Solution s = gauss_newton(d, o.max_iterations);
  AnisotropyFit f;
  f.shells = J;
  f.n_bins = int(d.bins());
  f.n_params = d.params();
  f.iterations = s.iterations;
  f.converged = s.converged;
  f.residual_s2 = s.rss / s.dof;
  f.A.resize(J);
  f.A_se.resize(J);
  f.cov.resize(std::size_t(J) * J);
  f.cov_unit.resize(std::size_t(J) * J);
  const int M = d.n_radial;
  for (int j = 0; j < J; ++j) {
    f.A[j] = s.p(M + j);
    for (int k = 0; k < J; ++k) {
      f.cov_unit[std::size_t(j) * J + k] = s.n_inv(M + j, M + k);
      f.cov[std::size_t(j) * J + k] = f.residual_s2 * s.n_inv(M + j, M + k);
    }
    f.A_se[j] = std::sqrt(std::max(0.0, f.cov[std::size_t(j) * J + j]));
  }
  f.index_j1 = weighted_index(f, 1);
  f.index_j3 = weighted_index(f, 3);
  // d index_j3 / d y_i = J_i . (N^-1 e_w), e_w the weights at the angular columns.
  f.gradient_j3.assign(d.bins(), 0.0);
  if (J >= 3) {
    Eigen::VectorXd ew = Eigen::VectorXd::Zero(d.params());
    double sw = 0;
    auto diag = [&](int j) { return f.cov_unit[std::size_t(j - 1) * J + (j - 1)]; };
    for (int j = 3; j <= J; ++j) sw += diag(j) > 0 ? 1.0 / diag(j) : 0.0;
    for (int j = 3; j <= J; ++j) {
      const double c = diag(j);
      ew(M + j - 1) = c > 0 && sw > 0 ? 1.0 / c / sw : 0.0;
    }
    const Eigen::VectorXd v = s.n_inv * ew;
    std::array<int, 5> col{};
    std::array<double, 5> val{};
    for (std::size_t i = 0; i < d.bins(); ++i) {
      const int n = jacobian_row(d, s.p, i, col, val);
      double g = 0;
      for (int u = 0; u < n; ++u) g += val[u] * v(col[u]);
      f.gradient_j3[i] = g;
    }
  }
  return f;
}

KnotSystematic knot_systematic(const LatticeMap& map, double index, const FitOptions& o) {
  FitOptions a = o, b = o;
  a.knot_spacing = 0.7 * o.knot_spacing;
  b.knot_spacing = 1.4 * o.knot_spacing;
  KnotSystematic k;
  k.fit_h07 = fit_anisotropy(map, a);
  k.fit_h14 = fit_anisotropy(map, b);
  k.index_h07 = k.fit_h07.index_j3.A;
  k.index_h14 = k.fit_h14.index_j3.A;
  k.systematic = std::max(std::fabs(k.index_h07 - index), std::fabs(k.index_h14 - index));
  return k;
}

Index equal_radius_index(const LatticeMap& map, int first_shell) {
  // groups of equal nominal |n|^2 with at least two distinct cos 4 theta
  std::map<int, std::vector<const LatticeBin*>> groups;
  for (const auto& b : map.bins)
    if (b.shell >= first_shell) groups[b.n2].push_back(&b);
  std::vector<std::vector<std::array<double, 2>>> g;  // per group: (cos 4t, ln E) of its bins
  std::size_t n = 0;
  for (const auto& [n2, members] : groups) {
    double cmin = 2, cmax = -2;
    for (const auto* b : members) {
      const double c = cos4(b->nx, b->ny);
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
    }
    if (cmax - cmin < 1e-9) continue;
    g.emplace_back();
    for (const auto* b : members) {
      check_bin(*b);
      g.back().push_back({cos4(b->nx, b->ny), std::log(b->E)});
    }
    n += members.size();
  }
  // ln E_i = alpha_group + ln(1 + A c_i), the intercepts profiled out: for a given A each alpha is
  // its group's mean of ln E_i - ln(1 + A c_i), so the residuals are those centred per group and
  // Gauss-Newton runs in A alone, with the centred Jacobian. This is the joint least-squares fit
  // (same A; its se the Schur complement of the intercepts, s^2 / sum j^2, dof n - groups - 1), in
  // O(bins) per iteration instead of a dense solve over thousands of groups (grid 362: minutes).
  const int G = int(g.size());
  if (G == 0 || n <= std::size_t(G) + 1) return {kNaN, kNaN};
  auto residuals = [&](double A, double& rss, double& jj, double& ej) {
    rss = jj = ej = 0;
    for (const auto& grp : g) {
      double rm = 0, jm = 0;
      for (const auto& [c, y] : grp) {
        rm += y - std::log1p(A * c);
        jm += c / (1.0 + A * c);
      }
      rm /= double(grp.size());
      jm /= double(grp.size());
      for (const auto& [c, y] : grp) {
        const double e = y - std::log1p(A * c) - rm, j = c / (1.0 + A * c) - jm;
        rss += e * e;
        jj += j * j;
        ej += e * j;
      }
    }
  };
  auto feasible_A = [&](double A) {
    for (const auto& grp : g)
      for (const auto& [c, y] : grp)
        if (!(1.0 + A * c > kMinFactor)) return false;
    return true;
  };
  double A = 0, rss = 0, jj = 0, ej = 0;
  residuals(A, rss, jj, ej);
  for (int it = 0; it < 200 && jj > 0; ++it) {
    const double step = ej / jj;  // e(A + d) ~ e - j d: least squares in d
    double t = 1.0, r2 = 0, jj2 = 0, ej2 = 0;
    bool taken = false;
    for (int h = 0; h < 50; ++h, t *= 0.5) {
      if (!feasible_A(A + t * step)) continue;
      residuals(A + t * step, r2, jj2, ej2);
      if (r2 <= rss) {
        taken = true;
        break;
      }
    }
    if (!taken) break;
    const bool done = std::fabs(t * step) < 1e-13 || rss - r2 <= 1e-15 * std::max(rss, 1e-300);
    A += t * step;
    rss = r2;
    jj = jj2;
    ej = ej2;
    if (done) break;
  }
  const double s2 = rss / double(n - std::size_t(G) - 1);
  return {A, jj > 0 ? std::sqrt(std::max(0.0, s2 / jj)) : kNaN};
}

}  // namespace sheardem::spectrum
