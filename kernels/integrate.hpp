// Velocity Verlet for peculiar velocities under simple shear (paper, Sec. II):
//   kick   c += dt/2 F/m  (SLLOD: c_x -= dt/2 rate c_y),  w += dt/2 T/I
//   drift  r += c dt, then the affine shift x += dgamma * y (dgamma = rate dt), then wrap
// The drift also accumulates the nonaffine displacement since the last rebuild and returns
// max |dr|^2, the one number the host reads each step (the rebuild check).
#pragma once
#include "system/system.hpp"

namespace sheardem {

struct IntegratorOptions {
  double dt = 0.0;
  double rate = 0.0;
  bool sllod = false;
  bool rotation = true;
};

template <class ExecSpace>
void kick(const System<ExecSpace>& sys, const IntegratorOptions& opt) {
  auto vx = sys.vx;
  auto vy = sys.vy;
  auto w = sys.omega;
  auto fx = sys.fx;
  auto fy = sys.fy;
  auto tq = sys.torque;
  auto d = sys.diameter;
  auto cum = sys.cumulative;
  const double h = 0.5 * opt.dt, inv_m = 1.0 / sys.mass, m = sys.mass;
  const double shear = opt.sllod ? opt.rate : 0.0;
  const bool rot = opt.rotation;
  Kokkos::parallel_for(
      "sheardem::Integrate::kick", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        const double cy = vy(i);
        // SLLOD's -rate c_y term feeds the kinetic part of the shear work: -rate m c_x c_y dt
        if (shear != 0.0) cum(i, tally::shear_work) -= m * vx(i) * cy * shear * h;
        vx(i) += h * (fx(i) * inv_m - shear * cy);
        vy(i) += h * fy(i) * inv_m;
        if (rot) {
          const double inertia = m * d(i) * d(i) / 8.0;
          w(i) += h * tq(i) / inertia;
        }
      });
}

// Returns max |dr|^2 over particles (nonaffine displacement since the last rebuild).
template <class ExecSpace>
double drift(const System<ExecSpace>& sys, const Box& box_after, const IntegratorOptions& opt) {
  auto x = sys.x;
  auto y = sys.y;
  auto vx = sys.vx;
  auto vy = sys.vy;
  auto drx = sys.drx;
  auto dry = sys.dry;
  const double dt = opt.dt, dgamma = opt.rate * opt.dt;
  const Box b = box_after;
  double max_dr2 = 0.0;
  Kokkos::parallel_reduce(
      "sheardem::Integrate::drift", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, double& local_max) {
        const double ddx = vx(i) * dt, ddy = vy(i) * dt;
        double xi = x(i) + ddx + dgamma * y(i);  // affine shift with the height before the move
        double yi = y(i) + ddy;
        b.wrap(xi, yi);
        x(i) = xi;
        y(i) = yi;
        const double rx = drx(i) + ddx, ry = dry(i) + ddy;
        drx(i) = rx;
        dry(i) = ry;
        const double r2 = rx * rx + ry * ry;
        // a NaN never compares greater: make it visible to the host check
        const double v = (r2 == r2) ? r2 : 1e300;
        if (v > local_max) local_max = v;
      },
      Kokkos::Max<double>(max_dr2));
  return max_dr2;
}

}  // namespace sheardem
