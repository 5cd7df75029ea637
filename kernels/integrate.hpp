// Velocity Verlet for peculiar velocities under simple shear (paper, Sec. II):
//   kick   c += dt/2 F/m  (SLLOD: c_x -= dt/2 rate c_y),  w += dt/2 T/I
//   drift  r += c dt, then the affine shift x += dgamma * y (dgamma = rate dt), then wrap
// The drift also accumulates the nonaffine displacement since the last rebuild and returns
// max |dr|^2 (the rebuild check) and the largest move of this step (the near slots' check,
// kernels/neighbor_list.hpp), the two numbers the host reads each step. The first kick and the
// drift run as one kernel (kick_drift); the second kick alone.
#pragma once
#include "system/system.hpp"

namespace sheardem {

struct IntegratorOptions {
  double dt = 0.0;
  double rate = 0.0;
  double dgamma = 0.0;  // rate * dt, resolved once (stages/simulation.hpp, RunSettings)
  bool sllod = false;
  bool rotation = true;
};

// Half a kick of particle i, in place: c += dt/2 (F/m - SLLOD rate c_y e_x), w += dt/2 T/I; the
// SLLOD term's part of the shear work (-rate m c_x c_y dt/2) goes to its cumulative tally.
// Returns the new c (the drift of kick_drift moves with it).
template <class ExecSpace>
struct HalfKick {
  typename System<ExecSpace>::template view<double*> vx, vy, w, fx, fy, tq, d;
  typename System<ExecSpace>::template view<double**> cum;
  double h, inv_m, m, shear;
  bool rot;
  HalfKick(const System<ExecSpace>& sys, const IntegratorOptions& opt)
      : vx(sys.vx), vy(sys.vy), w(sys.omega), fx(sys.fx), fy(sys.fy), tq(sys.torque), d(sys.diameter),
        cum(sys.cumulative), h(0.5 * opt.dt), inv_m(1.0 / sys.mass), m(sys.mass), shear(opt.sllod ? opt.rate : 0.0),
        rot(opt.rotation) {}

  KOKKOS_INLINE_FUNCTION void operator()(int i, double& cx, double& cy) const {
    cx = vx(i);
    cy = vy(i);
    if (shear != 0.0) cum(i, tally::shear_work) += 0.0 - m * cx * cy * shear * h;
    const double cy0 = cy;
    cx += h * (fx(i) * inv_m - shear * cy0);
    cy += h * fy(i) * inv_m;
    vx(i) = cx;
    vy(i) = cy;
    if (rot) {
      const double inertia = m * d(i) * d(i) / 8.0;
      w(i) += h * tq(i) / inertia;
    }
  }
};

template <class ExecSpace>
void kick(const System<ExecSpace>& sys, const IntegratorOptions& opt) {
  const HalfKick<ExecSpace> k(sys, opt);
  Kokkos::parallel_for(
      "sheardem::Integrate::kick", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        double cx, cy;
        k(i, cx, cy);
      });
}

// What a drift tells the host: over particles, the largest |dr|^2 (nonaffine displacement since
// the last rebuild) and the largest |c dt|^2 (this step's nonaffine move). A NaN shows as 1e300.
struct DriftMaxima {
  double dr2 = 0.0, step2 = 0.0;
};

// The first half kick and the drift, fused (one pass: each particle's kick then its move).
template <class ExecSpace>
DriftMaxima kick_drift(const System<ExecSpace>& sys, const Box& box_after, const IntegratorOptions& opt) {
  auto x = sys.x;
  auto y = sys.y;
  auto drx = sys.drx;
  auto dry = sys.dry;
  const HalfKick<ExecSpace> k(sys, opt);
  const double dt = opt.dt, dgamma = opt.dgamma;
  const Box b = box_after;
  DriftMaxima m;
  Kokkos::parallel_reduce(
      "sheardem::Integrate::kick_drift", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, double& local_max, double& local_step) {
        double cx, cy;
        k(i, cx, cy);
        const double ddx = cx * dt, ddy = cy * dt;
        double xi = x(i) + ddx + dgamma * y(i);  // affine shift with the height before the move
        double yi = y(i) + ddy;
        b.wrap(xi, yi);
        x(i) = xi;
        y(i) = yi;
        const double rx = drx(i) + ddx, ry = dry(i) + ddy;
        drx(i) = rx;
        dry(i) = ry;
        const double r2 = rx * rx + ry * ry, s2 = ddx * ddx + ddy * ddy;
        // a NaN never compares greater: make it visible to the host check
        const double v = (r2 == r2) ? r2 : 1e300, u = (s2 == s2) ? s2 : 1e300;
        if (v > local_max) local_max = v;
        if (u > local_step) local_step = u;
      },
      Kokkos::Max<double>(m.dr2), Kokkos::Max<double>(m.step2));
  return m;
}

}  // namespace sheardem
