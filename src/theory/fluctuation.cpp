#include "theory/fluctuation.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sheardem::theory {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// (e^z - 1) / z, 1 at z = 0.
cplx phi1(cplx z) { return std::abs(z) < 1e-8 ? 1.0 + 0.5 * z : (std::exp(z) - 1.0) / z; }

// L and the noise at one k in the eigenbasis of L: L = V diag(d) V^-1, Nt = V^-1 N V^-H.
struct Node {
  Mat4 V, Vinv, Nt;
  Vec4 d;
  double slowest_rate = 0;  // min |Re d|
  Node(const Mat4& L, const Mat4& N) {
    Eigen::ComplexEigenSolver<Mat4> s(L);
    V = s.eigenvectors();
    d = s.eigenvalues();
    Vinv = V.inverse();
    Nt = Vinv * N * Vinv.adjoint();
    slowest_rate = kInf;
    for (int i = 0; i < 4; ++i) slowest_rate = std::min(slowest_rate, std::abs(d(i).real()));
  }
  // Propagator and injected covariance of a step of length tau with this L held fixed.
  void half(double tau, Mat4& F, Mat4& Q) const {
    Mat4 q;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) q(i, j) = Nt(i, j) * tau * phi1((d(i) + std::conj(d(j))) * tau);
    F = V * (d * tau).array().exp().matrix().asDiagonal() * Vinv;
    Q = V * q * V.adjoint();
  }
  // The steady covariance if L stayed as it is: L X + X L^H + N = 0.
  Mat4 lyapunov() const {
    Mat4 x;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) x(i, j) = -Nt(i, j) / (d(i) + std::conj(d(j)));
    return V * x * V.adjoint();
  }
};

}  // namespace

Noise noise_from_name(const std::string& name) {
  if (name == "fdt") return Noise::fdt;
  if (name == "shear_stress") return Noise::shear_stress;
  if (name == "fdt+shear_stress") return Noise::fdt_shear_stress;
  throw std::invalid_argument("theory: unknown noise model '" + name + "'");
}
const char* name_of(Noise n) {
  switch (n) {
    case Noise::fdt: return "fdt";
    case Noise::shear_stress: return "shear_stress";
    case Noise::fdt_shear_stress: return "fdt+shear_stress";
  }
  return "?";
}
const char* description_of(Noise n) {
  switch (n) {
    case Noise::fdt:
      return "conserved stress noise <s s> = 2 theta0 (eta0, xi0) and heat-flux noise <q q> = 2 "
             "theta0^2 kappa0 (Landau-Lifshitz at theta0)";
    case Noise::shear_stress:
      return "random shear stress s_xy only, <s_xy s_xy> = 2 a theta0 eta0, a = "
             "noise_shear_amplitude";
    case Noise::fdt_shear_stress: return "fdt + shear_stress";
  }
  return "?";
}

Mat4 noise_covariance(const NoiseSpec& noise, const Coefficients& c, double kx, double ky) {
  const double f = c.phi0, eta = c.eta0 / f, xi = c.xi0 / f, kappa = c.kappa0 / f;
  const double k2 = kx * kx + ky * ky;
  Mat4 N = Mat4::Zero();
  if (noise.model != Noise::shear_stress) {  // FDT: velocity block = 2 theta0/phi0 x viscous block of L0
    const double a = 2 * c.theta0 / f;
    N(1, 1) = 2 * c.theta0 * c.theta0 / f * kappa * k2;
    N(2, 2) = a * (eta * k2 + xi * kx * kx);
    N(3, 3) = a * (eta * k2 + xi * ky * ky);
    N(2, 3) = N(3, 2) = a * xi * kx * ky;
  }
  if (noise.model != Noise::fdt) {  // f_x = i k_y s_xy, f_y = i k_x s_xy
    const double a = 2 * noise.shear_amplitude * c.theta0 * eta / f;
    N(2, 2) += a * ky * ky;
    N(3, 3) += a * kx * kx;
    N(2, 3) += a * kx * ky;
    N(3, 2) += a * kx * ky;
  }
  return N;
}

SteadyCovariance steady_covariance(const Coefficients& c, const NoiseSpec& noise, double kx,
                                   double ky, const SolverSpec& solver) {
  SteadyCovariance out;
  const double shear_speed = std::abs(c.eps * kx);  // |dk_y / dt| along the sheared wave vector
  const double dir = kx * c.eps >= 0 ? 1.0 : -1.0;  // going back in time, k_y moves by + eps k_x s
  double qy = ky;
  auto L = [&](double qx, double q) {
    return solver.omega_block ? hydro_matrix(c, qx, q) : Mat4(L0_matrix(c, qx, q) + c.eps * L1_matrix(c, qx, q));
  };
  Node node(L(kx, qy), noise_covariance(noise, c, kx, qy));
  Mat4 Phi = Mat4::Identity();
  for (out.steps = 1; out.steps <= solver.max_steps; ++out.steps) {
    const double dt_shear = shear_speed > 0 ? solver.k_step * std::hypot(kx, qy) / shear_speed : kInf;
    const double dt_relax = node.slowest_rate > 0 ? 1.0 / node.slowest_rate : kInf;
    const double dt = std::min(dt_shear, dt_relax);
    if (!std::isfinite(dt)) break;
    const double next_qy = qy + dir * shear_speed * dt;
    const Node older(L(kx, next_qy), noise_covariance(noise, c, kx, next_qy));
    Mat4 Fn, Qn, Fo, Qo;
    node.half(0.5 * dt, Fn, Qn);
    older.half(0.5 * dt, Fo, Qo);
    out.C += Phi * (Qn + Fn * Qo * Fn.adjoint()) * Phi.adjoint();
    Phi = Phi * Fn * Fo;
    const Mat4 tail = Phi * older.lyapunov() * Phi.adjoint();
    if (!out.C.allFinite() || !tail.allFinite()) break;
    bool done = true;
    for (int i = 0; i < 4; ++i)
      if (std::abs(tail(i, i)) > solver.tol * std::abs(out.C(i, i))) done = false;
    if (done) {
      out.converged = true;
      return out;
    }
    node = older;
    qy = next_qy;
  }
  out.C.setConstant(cplx(std::numeric_limits<double>::quiet_NaN(), 0));
  out.converged = false;
  return out;
}

double fluctuation_E(const Coefficients& c, const Mat4& C, double box_length) {
  return 0.5 * c.phi0 * box_length * box_length * (C(2, 2).real() + C(3, 3).real());
}

}  // namespace sheardem::theory
