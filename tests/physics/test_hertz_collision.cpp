// The Hertz-Mindlin law (contact.law = "hertz", physics/hertz_law.hpp) in the simulator: two disks
// colliding head-on, run by the force kernels of both shapes, against the closed form of the law's
// equation of motion. Along the line of centres the overlap obeys
//   m_eff xi'' = -K xi^(3/2) - c_T R^(1/4) xi^(1/4) xi',   K = k_hertz sqrt(R_eff), m_eff = 1/2,
// whose undamped contact time is t_c = 2 I xi_max / v, xi_max = (5 m_eff v^2 / (4 K))^(2/5),
// I = int_0^1 du / sqrt(1 - u^(5/2)) = (2/5) B(2/5, 1/2) (3.218 (m_eff^2 / (K^2 v))^(1/5): the 3D
// Hertz time 2.87 (m_eff^2 / (R E*^2 v))^(1/5) with K = 4/3 E* sqrt(R)). With Tsuji's damping a fine
// Runge-Kutta integration of the same equation is the reference (checked against the closed form
// without damping first), and its restitution is the deck's e_n to the accuracy of Tsuji's fit.
// Then a sheared packing: the energy budget closes to what hertz_law.hpp says it leaves open.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "physics/hertz_parameters.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;
using Exec = TEST_EXECSPACE;

struct Collision {
  double contact_time, restitution;
};

// The equation above, RK4 with step h, from xi = 0 at closing speed v until xi is back at 0 (the
// crossing interpolated); K = k_hertz sqrt(R_eff), c = the law's damping R_eff^(1/4).
Collision reference(double K, double c, double v, double h) {
  auto acc = [&](double xi, double rate) {
    const double x = xi > 0 ? xi : 0.0;
    return -(K * x * std::sqrt(x) + c * std::sqrt(std::sqrt(x)) * rate) / kReducedMass;
  };
  double xi = 0, u = v, t = 0;
  for (;;) {
    const double k1x = u, k1v = acc(xi, u);
    const double k2x = u + 0.5 * h * k1v, k2v = acc(xi + 0.5 * h * k1x, k2x);
    const double k3x = u + 0.5 * h * k2v, k3v = acc(xi + 0.5 * h * k2x, k3x);
    const double k4x = u + h * k3v, k4v = acc(xi + h * k3x, k4x);
    const double xn = xi + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x), un = u + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn < 0 && t > 0) {
      const double f = xi / (xi - xn);  // the crossing within the step
      return {t + f * h, -(u + f * (un - u)) / v};
    }
    xi = xn;
    u = un;
    t += h;
  }
}

double undamped_contact_time(double K, double v) {
  const double I = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double xi_max = std::pow(5.0 * kReducedMass * v * v / (4.0 * K), 0.4);
  return 2.0 * I * xi_max / v;
}

TEST(HertzCollision, ReferenceIntegrationMatchesTheClosedForm) {
  for (double v : {0.001, 0.01, 0.1}) {
    const Collision c = reference(0.25, 0.0, v, 1e-4 * undamped_contact_time(0.25, v));
    EXPECT_NEAR(c.contact_time, undamped_contact_time(0.25, v), 1e-6 * c.contact_time) << "v " << v;
    EXPECT_NEAR(c.restitution, 1.0, 1e-6);
  }
}

// Tsuji's dashpot: the restitution of the reference is e_n (to the fit's accuracy,
// hertz_parameters.hpp) and does not depend on the speed.
TEST(HertzCollision, TsujiDampingGivesTheDecksRestitutionAtEverySpeed) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.95}) {
    const double kh = 0.5, damping = tsuji_damping(tsuji_alpha(e), kh), R = 0.25;
    const double K = kh * std::sqrt(R), c = damping * std::sqrt(std::sqrt(R));
    for (double v : {0.001, 0.1}) {
      const Collision r = reference(K, c, v, 2e-5 * undamped_contact_time(K, v));
      EXPECT_NEAR(r.restitution, e, 1.2e-3) << "e_n " << e << ", v " << v;
    }
  }
}

// Two disks (small and large) on a line, closing at v, in the simulator: every step's separation
// read back, the contact from the first step at which they overlap to the first at which they do
// not; the restitution from the velocities after.
Collision simulated(ForceKernel kernel, double v, double dt) {
  const Params p = test::deck("[system]\nn_particles = 4\nphi = 0.01\nrelax_steps = 0\n[contact]\nlaw = \"hertz\"\n"
                              "[shear]\nrate = 0\n[run]\nsteps = 1\nreorder_every = 0\ndt = " + std::to_string(dt) + "\n");
  Simulation<Exec> sim(p);
  sim.use_force_kernel(kernel);
  HostSystem h(2);
  const double L = p.system.box_length, ds = p.system.d_small, dl = p.system.d_large;
  const double gap = 0.01;
  for (int i = 0; i < 2; ++i) {
    h.id[i] = std::uint64_t(i);
    h.species[i] = i;
    h.diameter[i] = i == 0 ? ds : dl;
    h.y[i] = 0.5 * L;
    h.vx[i] = i == 0 ? 0.5 * v : -0.5 * v;
  }
  h.x[0] = 0.5 * L - 0.5 * (0.5 * (ds + dl) + gap);
  h.x[1] = 0.5 * L + 0.5 * (0.5 * (ds + dl) + gap);
  sim.set_particles(h);
  sim.begin_shear();
  double t_in = -1, t_out = -1;
  for (int s = 1; s < 1000000 && t_out < 0; ++s) {
    sim.step();
    const auto x = test::host_vector(sim.system().x);  // (the order is the start's: no reorder)
    const bool touching = std::fabs(x[0] - x[1]) < 0.5 * (ds + dl);
    if (touching && t_in < 0) t_in = sim.time();
    if (!touching && t_in >= 0) t_out = sim.time();
  }
  const HostSystem end = host_copy(sim.system());
  EXPECT_EQ(end.id[0], 0u);
  EXPECT_EQ(sim.rebuilds(), 1);
  EXPECT_EQ(end.vy[0], 0.0);  // head-on: no tangential force, no spin
  EXPECT_EQ(end.omega[0], 0.0);
  return {t_out - t_in, (end.vx[1] - end.vx[0]) / v};
}

TEST(HertzCollision, HeadOnOnBothShapesMatchesTheReference) {
  const Params p = test::deck("[contact]\nlaw = \"hertz\"\n");
  const double ri = 0.5 * p.system.d_small, rj = 0.5 * p.system.d_large, R = ri * rj / (ri + rj);
  const double damping = tsuji_damping(p.contact.alpha_tsuji, p.contact.k_hertz);
  const double K = p.contact.k_hertz * std::sqrt(R), c = damping * std::sqrt(std::sqrt(R));
  const double v = 0.01, dt = 2e-3;
  const Collision ref = reference(K, c, v, 1e-5 * undamped_contact_time(K, v));
  EXPECT_NEAR(ref.restitution, p.contact.e_n, 1.2e-3);
  RecordProperty("reference_contact_time", std::to_string(ref.contact_time));
  RecordProperty("reference_restitution", std::to_string(ref.restitution));
  const bool newton = default_force_kernel<Exec>() == ForceKernel::newton;
  for (ForceKernel k : {ForceKernel::gather, ForceKernel::newton}) {
    if (k == ForceKernel::newton && !newton) continue;
    const Collision s = simulated(k, v, dt);
    const char* shape = k == ForceKernel::gather ? "gather" : "newton";
    RecordProperty(std::string(shape) + "_contact_time", std::to_string(s.contact_time));
    RecordProperty(std::string(shape) + "_restitution", std::to_string(s.restitution));
    EXPECT_NEAR(s.contact_time, ref.contact_time, 2 * dt) << shape << " (reference " << ref.contact_time << ")";
    EXPECT_NEAR(s.restitution, ref.restitution, 5e-4) << shape;
  }
}

}  // namespace

namespace {
// The energy budget of a sheared Hertz packing: work = dissipation + change of kinetic and elastic
// energy. Frictionless, every term is the law's and closes to the integrator's error, as for the
// linear law (test_shear: 1e-3 of the work); frictional, the residual also holds the change of the
// Mindlin spring's energy with the contact radius at fixed spring (hertz_law.hpp), reported here.
double hertz_residual_over_work(double mu) {
  Params p = test::deck(std::string("[system]\nn_particles = 512\nphi = 0.84\nrelax_steps = 3000\n"
                                    "[contact]\nlaw = \"hertz\"\nmu = ") +
                        std::to_string(mu) + "\n[shear]\nrate = 2.5e-3\n[run]\ndt = 0.02\nskin = 0.3\n");
  Simulation<Exec> sim(p);
  sim.initialize();
  const test::Budget e = test::sheared_budget(sim, 4000);  // strain 0.2 (test_shear's scene)
  EXPECT_GT(e.work, 0.0);
  EXPECT_GT(e.diss_normal, 0.0);
  return e.residual / e.work;
}

TEST(HertzShear, EnergyBudgetCloses) {
  const double frictionless = hertz_residual_over_work(0.0), frictional = hertz_residual_over_work(0.5);
  RecordProperty("residual_over_work_mu0", std::to_string(frictionless));
  RecordProperty("residual_over_work_mu05", std::to_string(frictional));
  EXPECT_LT(std::fabs(frictionless), 1e-3);
  EXPECT_LT(std::fabs(frictional), 0.05);
}
}  // namespace
