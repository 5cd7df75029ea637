// Velocity Verlet for peculiar velocities under simple shear (paper, Sec. II):
//   kick   c += dt/2 F/m  (SLLOD: c_x -= dt/2 rate c_y),  w += dt/2 T/I
//   drift  r += c dt, then the affine shift x += dgamma * y (dgamma = rate dt), then wrap
// The drift also accumulates the nonaffine displacement since the last rebuild and returns
// max |dr|^2 (the rebuild check) and the largest move of this step (the near slots' check,
// kernels/neighbor_list.hpp), the two numbers the host reads each step. The first kick and the
// drift run as one kernel (kick_drift); the second kick alone (kick), or as the tail of the
// forces (SecondKick: on the host in the forces' own parallel region, kernels/forces.hpp).
#pragma once
#include <type_traits>

#include "system/box.hpp"
#include "system/system.hpp"

namespace sheardem {

struct IntegratorOptions {
  double dt = 0.0;
  double rate = 0.0;
  double dgamma = 0.0;  // rate * dt, resolved once (stages/simulation.hpp, RunSettings)
  bool sllod = false;
  bool rotation = true;
};

// Half a kick of one particle: c += dt/2 (F/m - SLLOD rate c_y e_x), and (spin, with rotation)
// w += dt/2 T/I, I = m d^2 / 8. The SLLOD term's part of the shear work (-rate m c_x c_y dt/2,
// from the c before the kick) is returned in `work`, for the particle's cumulative tally.
struct HalfKick {
  double h, inv_m, m, shear;
  bool rot;
  HalfKick(double mass, const IntegratorOptions& opt)
      : h(0.5 * opt.dt), inv_m(1.0 / mass), m(mass), shear(opt.sllod ? opt.rate : 0.0), rot(opt.rotation) {}

  KOKKOS_FORCEINLINE_FUNCTION void operator()(double& cx, double& cy, double fx, double fy, double& work) const {
    work = 0.0 - m * cx * cy * shear * h;
    const double cy0 = cy;
    cx += h * (fx * inv_m - shear * cy0);
    cy += h * fy * inv_m;
  }
  KOKKOS_FORCEINLINE_FUNCTION double spin(double w, double tq, double d) const {
    const double inertia = m * d * d / 8.0;
    return w + h * tq / inertia;
  }
};

// The drift of one particle after its kick: r += c dt, then the affine shift x += dgamma y (the
// height before the move), then the wrap; the displacement since the rebuild grows by c dt.
// r2 = |dr|^2 and s2 = |c dt|^2, a NaN made 1e300 (a NaN never compares greater: this makes it
// visible to the host's check).
struct Drift {
  double dt, dgamma;
  Box box;
  KOKKOS_FORCEINLINE_FUNCTION void operator()(double cx, double cy, double& x, double& y, double& drx, double& dry,
                                         double& r2, double& s2) const {
    const double ddx = cx * dt, ddy = cy * dt;
    double xi = x + ddx + dgamma * y;
    double yi = y + ddy;
    box.wrap(xi, yi);
    x = xi;
    y = yi;
    drx += ddx;
    dry += ddy;
    const double r = drx * drx + dry * dry, s = ddx * ddx + ddy * ddy;
    r2 = (r == r) ? r : 1e300;
    s2 = (s == s) ? s : 1e300;
  }
};

// What a drift tells the host: over particles, the largest |dr|^2 (nonaffine displacement since
// the last rebuild) and the largest |c dt|^2 (this step's nonaffine move). A NaN shows as 1e300.
struct DriftMaxima {
  double dr2 = 0.0, step2 = 0.0;
};

// The two shapes of the integration loops (the same laws, the same bits):
//   device: one work item per particle;
//   host: a work item per chunk of particles, the chunk one SIMD loop over raw pointers (g++
//         does not vectorize a Kokkos lambda's per-index calls: 2.5x slower, bench integ at
//         N = 8192 on 1 thread, 9.7 against 3.9 ns per particle-step).
// (Either on a host backend, where tests compare them: test_golden IntegrationShapesAgreeBitwise.)
enum class IntegrationShape { per_particle, chunks };
template <class ExecSpace>
constexpr bool host_integration() {
  return std::is_same<typename ExecSpace::memory_space, Kokkos::HostSpace>::value;
}
template <class ExecSpace>
constexpr IntegrationShape default_integration_shape() {
  return host_integration<ExecSpace>() ? IntegrationShape::chunks : IntegrationShape::per_particle;
}
constexpr int kIntegrationChunk = 512;

// The state the integration loops touch, as raw pointers (host shape).
struct IntegrationArrays {
  double *__restrict x, *__restrict y, *__restrict vx, *__restrict vy, *__restrict w;
  const double *__restrict fx, *__restrict fy, *__restrict tq, *__restrict d;
  double *__restrict drx, *__restrict dry, *__restrict cum;
  int n, cum_stride;
  template <class ExecSpace>
  explicit IntegrationArrays(const System<ExecSpace>& sys)
      : x(sys.x.data()), y(sys.y.data()), vx(sys.vx.data()), vy(sys.vy.data()), w(sys.omega.data()),
        fx(sys.fx.data()), fy(sys.fy.data()), tq(sys.torque.data()), d(sys.diameter.data()), drx(sys.drx.data()),
        dry(sys.dry.data()), cum(sys.cumulative.data()), n(sys.n), cum_stride(int(sys.cumulative.stride(0))) {}

  // The chunks of kIntegrationChunk particles (the host shape's work items).
  int chunks() const { return (n + kIntegrationChunk - 1) / kIntegrationChunk; }

  // chunk c: half a kick, then (WithDrift) the move; maxima of the drift's r2 and s2.
  // (Rotation a template argument: a branch on it in the loop stops g++ vectorizing.)
  template <bool WithDrift>
  void run(int c, const HalfKick& k, const Drift& dr, double& max_r2, double& max_s2) const {
    const int i0 = c * kIntegrationChunk, i1 = kmin(n, i0 + kIntegrationChunk);
    if (k.rot) run<WithDrift, true>(i0, i1, k, dr, max_r2, max_s2);
    else run<WithDrift, false>(i0, i1, k, dr, max_r2, max_s2);
  }
  template <bool WithDrift, bool Rot>
  void run(int i0, int i1, const HalfKick& k, const Drift& dr, double& max_r2, double& max_s2) const {
    double *__restrict x_ = x, *__restrict y_ = y, *__restrict vx_ = vx, *__restrict vy_ = vy, *__restrict w_ = w;
    const double *__restrict fx_ = fx, *__restrict fy_ = fy, *__restrict tq_ = tq, *__restrict d_ = d;
    double *__restrict drx_ = drx, *__restrict dry_ = dry, *__restrict cum_ = cum;
    const int cs = cum_stride;
    const HalfKick kk = k;
    const Drift dd = dr;
    const bool sllod = k.shear != 0.0;
    double m1 = max_r2, m2 = max_s2;
#pragma omp simd reduction(max : m1, m2)
    for (int i = i0; i < i1; ++i) {
      double cx = vx_[i], cy = vy_[i], work;
      kk(cx, cy, fx_[i], fy_[i], work);
      if (sllod) cum_[i * cs + tally::shear_work] += work;
      vx_[i] = cx;
      vy_[i] = cy;
      if constexpr (Rot) w_[i] = kk.spin(w_[i], tq_[i], d_[i]);
      if constexpr (WithDrift) {
        double xi = x_[i], yi = y_[i], rx = drx_[i], ry = dry_[i], r2, s2;
        dd(cx, cy, xi, yi, rx, ry, r2, s2);
        x_[i] = xi;
        y_[i] = yi;
        drx_[i] = rx;
        dry_[i] = ry;
        m1 = r2 > m1 ? r2 : m1;
        m2 = s2 > m2 ? s2 : m2;
      }
    }
    max_r2 = m1;
    max_s2 = m2;
  }
};

// Half a kick of particle i on the System's Views (the device shape): c, w, and the SLLOD term's
// shear work into its tally; the new c returned (the drift of kick_drift moves with it).
template <class ExecSpace>
struct KickParticle {
  typename System<ExecSpace>::template view<double*> vx, vy, w, fx, fy, tq, d;
  typename System<ExecSpace>::template view<double**> cum;
  HalfKick k;
  KickParticle(const System<ExecSpace>& sys, const IntegratorOptions& opt)
      : vx(sys.vx), vy(sys.vy), w(sys.omega), fx(sys.fx), fy(sys.fy), tq(sys.torque), d(sys.diameter),
        cum(sys.cumulative), k(sys.mass, opt) {}
  KOKKOS_INLINE_FUNCTION void operator()(int i, double& cx, double& cy) const {
    cx = vx(i);
    cy = vy(i);
    double work;
    k(cx, cy, fx(i), fy(i), work);
    if (k.shear != 0.0) cum(i, tally::shear_work) += work;
    vx(i) = cx;
    vy(i) = cy;
    if (k.rot) w(i) = k.spin(w(i), tq(i), d(i));
  }
};

// The second half kick: c(t + dt) from F(t + dt).
template <class ExecSpace>
void kick(const System<ExecSpace>& sys, const IntegratorOptions& opt,
          IntegrationShape shape = default_integration_shape<ExecSpace>());

// The second half kick as the forces' tail (kernels/forces.hpp, NoTail): a chunk of the host
// shape at a time in the forces' parallel region (host newton), else kick() as its own kernel.
template <class ExecSpace>
struct SecondKick {
  System<ExecSpace> sys;
  IntegratorOptions opt;
  int chunks() const { return IntegrationArrays(sys).chunks(); }
  void chunk(int c) const {
    double r2 = 0.0, s2 = 0.0;
    IntegrationArrays(sys).template run<false>(c, HalfKick(sys.mass, opt), Drift{}, r2, s2);
  }
  void launch() const { kick(sys, opt); }
};

template <class ExecSpace>
void kick(const System<ExecSpace>& sys, const IntegratorOptions& opt, IntegrationShape shape) {
  if constexpr (host_integration<ExecSpace>()) {
    if (shape == IntegrationShape::chunks) {
      const SecondKick<ExecSpace> second{sys, opt};
      Kokkos::parallel_for("sheardem::Integrate::kick", Kokkos::RangePolicy<ExecSpace>(0, second.chunks()),
                           [=](const int c) { second.chunk(c); });
      return;
    }
  }
  const KickParticle<ExecSpace> kick_particle(sys, opt);
  Kokkos::parallel_for(
      "sheardem::Integrate::kick", Kokkos::RangePolicy<ExecSpace>(0, sys.n), KOKKOS_LAMBDA(const int i) {
        double cx, cy;
        kick_particle(i, cx, cy);
      });
}

// The first half kick and the drift, fused (one pass: each particle's kick then its move).
template <class ExecSpace>
DriftMaxima kick_drift(const System<ExecSpace>& sys, const Box& box_after, const IntegratorOptions& opt,
                       IntegrationShape shape = default_integration_shape<ExecSpace>()) {
  const HalfKick k(sys.mass, opt);
  const Drift dr{opt.dt, opt.dgamma, box_after};
  DriftMaxima m;
  if constexpr (host_integration<ExecSpace>()) {
    if (shape == IntegrationShape::chunks) {
      const IntegrationArrays a(sys);
      Kokkos::parallel_reduce(
          "sheardem::Integrate::kick_drift", Kokkos::RangePolicy<ExecSpace>(0, a.chunks()),
          [=](const int c, double& local_max, double& local_step) {
            a.template run<true>(c, k, dr, local_max, local_step);
          },
          Kokkos::Max<double>(m.dr2), Kokkos::Max<double>(m.step2));
      return m;
    }
  }
  auto x = sys.x;
  auto y = sys.y;
  auto drx = sys.drx;
  auto dry = sys.dry;
  const KickParticle<ExecSpace> kick_particle(sys, opt);
  Kokkos::parallel_reduce(
      "sheardem::Integrate::kick_drift", Kokkos::RangePolicy<ExecSpace>(0, sys.n),
      KOKKOS_LAMBDA(const int i, double& local_max, double& local_step) {
        double cx, cy;
        kick_particle(i, cx, cy);
        double xi = x(i), yi = y(i), rx = drx(i), ry = dry(i), r2, s2;
        dr(cx, cy, xi, yi, rx, ry, r2, s2);
        x(i) = xi;
        y(i) = yi;
        drx(i) = rx;
        dry(i) = ry;
        if (r2 > local_max) local_max = r2;
        if (s2 > local_step) local_step = s2;
      },
      Kokkos::Max<double>(m.dr2), Kokkos::Max<double>(m.step2));
  return m;
}

}  // namespace sheardem
