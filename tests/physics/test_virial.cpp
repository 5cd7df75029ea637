// The stress the time series reports against a plain host sum over all pairs: a random,
// unrelaxed (heavily overlapping) configuration with random velocities and spins, a
// Lees-Edwards offset that is no simple fraction of L and a shear rate large enough for the
// mean-flow term of the dashpots to count. The oracle finds each pair's image itself (the
// nearest of the sheared lattice of images, not Box::minimum_image), calls the contact law on it
// and sums P_ab L^2 = sum_i m c_a c_b + sum_pairs r_a F_b; the forces on every particle too.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <variant>
#include <string>

#include "stages/timeseries_row.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

struct HostSums {
  double kxx = 0, kxy = 0, kyy = 0;          // sum m c_a c_b
  double pxx = 0, pxy = 0, pyx = 0, pyy = 0;  // sum over pairs r_a F_b
  double scale = 0;                           // sum |r| |F|: the size of the terms
  int contacts = 0, across_boundary = 0;
  std::vector<double> fx, fy, torque;
};

HostSums host_pair_sum(const HostParticles& h, const Box& b, const HookeLaw& law, double dt, double mass) {
  const int n = int(h.x.size());
  HostSums s;
  s.fx.assign(n, 0.0);
  s.fy.assign(n, 0.0);
  s.torque.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    s.kxx += mass * h.vx[i] * h.vx[i];
    s.kxy += mass * h.vx[i] * h.vy[i];
    s.kyy += mass * h.vy[i] * h.vy[i];
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      // the image of j at (x_j + k offset + m L, y_j + k L) nearest to i
      double best = 1e300, dx = 0, dy = 0;
      int ky = 0;
      for (int k = -1; k <= 1; ++k) {
        for (int m = -2; m <= 2; ++m) {
          const double ex = h.x[i] - (h.x[j] + k * b.offset + m * b.L), ey = h.y[i] - (h.y[j] + k * b.L);
          if (ex * ex + ey * ey < best) {
            best = ex * ex + ey * ey;
            dx = ex;
            dy = ey;
            ky = k;
          }
        }
      }
      ContactInput in{};
      in.dx = dx;
      in.dy = dy;
      in.ri = 0.5 * h.diameter[i];
      in.rj = 0.5 * h.diameter[j];
      // full velocities u = c + rate y e_x; the image of j moves with the flow at its own height
      in.dvx = (h.vx[i] + b.rate * h.y[i]) - (h.vx[j] + b.rate * (h.y[j] + ky * b.L));
      in.dvy = h.vy[i] - h.vy[j];
      in.wi = h.omega[i];
      in.wj = h.omega[j];
      in.sx = in.sy = 0.0;  // a fresh list: no spring yet
      const ContactOutput c = law.evaluate(in, dt);
      if (!c.touching) continue;
      ++s.contacts;
      s.across_boundary += ky != 0;
      s.pxx += dx * c.fx;
      s.pxy += dx * c.fy;
      s.pyx += dy * c.fx;
      s.pyy += dy * c.fy;
      s.scale += std::sqrt(best) * std::hypot(c.fx, c.fy);
      s.fx[i] += c.fx;
      s.fy[i] += c.fy;
      s.fx[j] -= c.fx;
      s.fy[j] -= c.fy;
      s.torque[i] += c.ti;
      s.torque[j] += c.tj;
    }
  }
  return s;
}

TEST(Virial, ReportedStressEqualsHostPairSumAcrossTheLeesEdwardsBoundary) {
  const int n = 600;
  Params p = test::deck("[system]\nn_particles = 600\nphi = 0.86\n[shear]\nrate = 0.05\n[run]\nreorder_every = 0\n");
  Simulation<Exec> sim(p);
  Rng rng(2024);
  HostParticles h = random_configuration(n, p.system.d_small, p.system.d_large, p.system.box_length, rng);
  for (int i = 0; i < n; ++i) {
    h.vx[i] = 0.2 * (rng.uniform() - 0.5);
    h.vy[i] = 0.2 * (rng.uniform() - 0.5);
    h.omega[i] = 0.4 * (rng.uniform() - 0.5);
  }
  sim.set_particles(h);
  const double L = p.system.box_length;
  sim.box().offset = 0.3819660112501051 * L;  // 2 - golden ratio: no simple fraction of L
  sim.rebuild();                              // reorder_every = 0: the order stays h's
  ASSERT_TRUE(sim.law().frictional());
  // one force evaluation as a step does it (springs advanced by dt from zero), instant tallies on
  sim.forces(ForceOptions::step(p.run.dt, 0.0, false, true));
  const Totals t = reduce_totals(sim.system());

  const HostSums s = host_pair_sum(h, sim.box(), std::get<HookeLaw>(sim.law().law), p.run.dt, sim.system().mass);
  ASSERT_GT(s.contacts, n);  // dense: more than one contact per disk
  ASSERT_GT(s.across_boundary, 10) << "the configuration must load pairs across the sheared boundary";
  EXPECT_EQ(t.contacts, double(s.contacts));

  RowContext ctx{};
  ctx.area = L * L;
  ctx.n = n;
  const std::vector<double> row = timeseries_row(t, ctx);
  const auto& names = timeseries_columns();
  ASSERT_EQ(row.size(), names.size());
  std::map<std::string, double> col;
  for (std::size_t k = 0; k < names.size(); ++k) col[names[k]] = row[k];
  const double A = L * L, tol = 1e-12 * s.scale / A;
  EXPECT_NEAR(col.at("pxx"), (s.kxx + s.pxx) / A, tol);
  EXPECT_NEAR(col.at("pxy"), (s.kxy + s.pxy) / A, tol);
  EXPECT_NEAR(col.at("pyx"), (s.kxy + s.pyx) / A, tol);
  EXPECT_NEAR(col.at("pyy"), (s.kyy + s.pyy) / A, tol);
  EXPECT_NEAR(col.at("pressure"), 0.5 * (s.kxx + s.kyy + s.pxx + s.pyy) / A, tol);
  EXPECT_NEAR(col.at("shear_stress"), -(s.kxy + 0.5 * (s.pxy + s.pyx)) / A, tol);
  // friction makes the contact virial asymmetric; the test must see it to pin pxy and pyx apart
  EXPECT_GT(std::abs(s.pxy - s.pyx), 1e3 * tol * A);

  const auto fx = test::host_vector(sim.system().fx), fy = test::host_vector(sim.system().fy);
  const auto tq = test::host_vector(sim.system().torque);
  const double ftol = 1e-12 * s.scale / n;
  for (int i = 0; i < n; ++i) {
    ASSERT_NEAR(fx[i], s.fx[i], ftol) << "particle " << i;
    ASSERT_NEAR(fy[i], s.fy[i], ftol) << "particle " << i;
    ASSERT_NEAR(tq[i], s.torque[i], ftol) << "particle " << i;
  }
}

}  // namespace
