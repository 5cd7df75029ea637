// The resolved deck: every input with the value the run used, derived values in check tables,
// comments with units. Reading it back gives the same Params (tested), so a run's output folder
// holds everything needed to repeat it.
#include <fmt/format.h>

#include <string>

#include "deck/deck.hpp"
#include "deck/format.hpp"

namespace sheardem {

namespace {

using deck::toml_real;
using deck::toml_reals;
using deck::toml_string;

class Writer {
 public:
  void header(std::string_view name, std::string_view comment) {
    out_ += fmt::format("\n[{}]  # {}\n", name, comment);
  }
  void entry(std::string_view key, const std::string& value, std::string_view comment) {
    out_ += fmt::format("{:<36}  # {}\n", fmt::format("{} = {}", key, value), comment);
  }
  void real(std::string_view key, double x, std::string_view comment) { entry(key, toml_real(x), comment); }
  void integer(std::string_view key, std::int64_t x, std::string_view comment) {
    entry(key, fmt::format("{}", x), comment);
  }
  void boolean(std::string_view key, bool x, std::string_view comment) {
    entry(key, x ? "true" : "false", comment);
  }
  void line(std::string_view text) { out_ += fmt::format("{}\n", text); }
  const std::string& text() const { return out_; }

 private:
  std::string out_;
};

// A comment must stay on its line whatever the deck's file name holds.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

void write_system(Writer& w, const SystemParams& s) {
  w.header("system", "the packing: N bidisperse disks in a periodic square box");
  w.integer("n_particles", s.n_particles, "N, even: N/2 small + N/2 large disks");
  w.real("phi", s.phi, "area fraction sum(pi d_i^2 / 4) / L^2, 0 < phi < 0.95");
  w.real("diameter_ratio", s.diameter_ratio, "d_large / d_small, 1..3");
  w.integer("seed", static_cast<std::int64_t>(s.seed), "initial positions (same on every backend)");
  w.integer("relax_steps", s.relax_steps, "max steepest-descent iterations removing initial overlaps");
  w.real("relax_overlap", s.relax_overlap, "stop relaxing below this max overlap, in d_m");
  w.header("system.derived", "checks, computed from the inputs above; delete after editing them");
  w.real("d_small", s.d_small, "small diameter in d_m: 2 / (1 + diameter_ratio)");
  w.real("d_large", s.d_large, "large diameter in d_m: diameter_ratio * d_small");
  w.real("box_length", s.box_length, "L in d_m: sqrt(sum(pi d_i^2 / 4) / phi)");
}

void write_contact(Writer& w, const ContactParams& c) {
  w.header("contact", "linear spring-dashpot with Coulomb friction; masses m = 1");
  const auto write_restitution = [&] {
    w.real("e_n", c.e_n, "normal restitution coefficient, 0 < e_n < 1");
    w.real("t_m", c.t_m, "time unit eta_n / k_n (everything else is in units of it)");
  };
  const auto write_stiffness = [&] {
    w.real("k_n", c.k_n, "normal spring constant, in m / t_m^2");
    w.real("eta_n", c.eta_n, "normal damping, in m / t_m");
  };
  // Inputs are the pair the original deck gave; the other pair is a derived check.
  if (c.given_stiffness)
    write_stiffness();
  else
    write_restitution();
  w.real("kt_over_kn", c.kt_over_kn, "tangential / normal spring constant, 0..10");
  w.real("etat_over_etan", c.etat_over_etan, "tangential / normal damping, 0..10");
  w.real("mu", c.mu, "Coulomb friction coefficient, 0..10 (0: frictionless)");
  w.boolean("rotation", c.rotation, "integrate the disks' spins");
  w.header("contact.derived", "checks, computed from the inputs above; delete after editing them");
  if (c.given_stiffness)
    write_restitution();
  else
    write_stiffness();
  w.real("k_t", c.k_t, "tangential spring constant kt_over_kn * k_n, in m / t_m^2");
  w.real("eta_t", c.eta_t, "tangential damping etat_over_etan * eta_n, in m / t_m");
}

void write_shear(Writer& w, const ShearParams& s) {
  w.header("shear", "simple shear with Lees-Edwards boundaries");
  w.real("rate", s.rate, "shear rate gammadot in 1 / t_m, 0..1");
  w.boolean("sllod", s.sllod, "SLLOD term -gammadot * c_y in the x equation");
}

void write_run(Writer& w, const RunParams& r) {
  w.header("run", "integration");
  w.real("dt", r.dt, "time step in t_m, 0 < dt <= dt_max");
  // Only the one of strain/steps that the original deck used is an input (else they contradict).
  if (r.given_steps)
    w.integer("steps", r.steps, "number of steps");
  else
    w.real("strain", r.strain, "total strain to reach");
  w.real("skin", r.skin, "Verlet skin in d_m, 0.01..2");
  w.integer("reorder_every", r.reorder_every, "spatial reordering every this many neighbour rebuilds (0: never)");
  w.real("progress_seconds", r.progress_seconds, "seconds between progress lines on stderr (0: off)");
  w.entry("backend", toml_string(r.backend), "\"default\", \"serial\", \"openmp\" or \"cuda\"");
  w.header("run.derived", "checks, computed from the inputs above; delete after editing them");
  w.real("dt_max", r.dt_max, "stability bound on dt in t_m (docs/deck.md)");
  if (r.given_steps)
    w.real("strain", r.strain, "strain reached: rate * dt * steps");
  else
    w.integer("steps", r.steps, "number of steps: ceil(strain / (rate * dt))");
}

void write_output(Writer& w, const OutputParams& o) {
  w.header("output", "files written by the run");
  w.entry("dir", toml_string(o.dir), "output folder");
  w.integer("timeseries_every", o.timeseries_every, "steps between time-series rows");
  w.integer("snapshot_every", o.snapshot_every, "steps between snapshots (0: none)");
  w.entry("snapshot_strains", toml_reals(o.snapshot_strains), "extra snapshots at these strains");
  w.integer("checkpoint_every", o.checkpoint_every, "steps between checkpoints");
  w.boolean("energy_budget", o.energy_budget, "accumulate shear work and dissipation every step");
}

// [spectrum]: the section of the spectrum stage
void write_spectrum(Writer& w, const SpectrumParams& q) {
  w.header("spectrum", "E(k) of the nonaffine velocities (docs/spectrum.md)");
  w.boolean("enabled", q.enabled, "sample E(k) during the run");
  w.integer("grid", q.grid, "k-grid points per axis (even)");
  w.entry("method", toml_string(q.method), "\"fast\" (NUFFT) or \"exact\" (direct sum)");
  w.real("tolerance", q.tolerance, "requested relative error of the fast path");
  w.real("strain_min", q.strain_min, "first strain sampled");
  w.real("strain_max", q.strain_max, "last strain sampled");
  w.integer("every", q.every, "steps between samples");
  w.entry("file", toml_string(q.file), "output file in output.dir");
}

// [theory]: the section of the theory stage (phi0, eps, box_length written as resolved)
void write_theory(Writer& w, const TheoryParams& t) {
  w.header("theory", "hydrodynamic modes of the continuum model (docs/theory.md)");
  w.entry("closure", toml_string(t.closure), "\"jenkins_richman\", \"garzo_dufty\" or \"given\"");
  w.entry("contact", toml_string(t.contact), "\"none\" (option A) or \"frictional\" (option B)");
  if (t.mu_c_from.empty())
    w.real("mu_c", t.mu_c, "option B: eta_con = mu_c p_con / eps");
  else {
    w.entry("mu_c_from", toml_string(t.mu_c_from), "option B: mu_c = steady sigma_xy / p of this run");
    w.real("mu_c_shift_se", t.mu_c_shift_se, "mu_c = that mean + shift * its standard error");
  }
  w.boolean("omega_block", t.omega_block, "/exact, /fluctuation: full L (true) or L0 + eps L1 (false)");
  w.real("phi0", t.phi0, "homogeneous area fraction");
  w.real("eps", t.eps, "scaled shear rate gammadot t_m");
  w.real("theta0", t.theta0, "homogeneous temperature (0: from eps^2 eta = chi)");
  w.real("a0_over_kn", t.a0_over_kn, "p_con prefactor a0 / k_n");
  w.real("phi_inf", t.phi_inf, "closest packing of p_con");
  w.real("phi_c", t.phi_c, "critical area fraction of p_con");
  if (t.closure == "given") {
    w.real("p0", t.p0, "pressure");
    w.real("p_phi", t.p_phi, "dp / dphi");
    w.real("p_theta", t.p_theta, "dp / dtheta");
    w.real("eta0", t.eta0, "shear viscosity");
    w.real("eta_phi", t.eta_phi, "d eta / dphi");
    w.real("eta_theta", t.eta_theta, "d eta / dtheta");
    w.real("xi0", t.xi0, "bulk viscosity");
    w.real("kappa0", t.kappa0, "thermal conductivity");
    w.real("omega_phi", t.omega_phi, "eps^2 eta_phi - chi_phi (B9)");
    w.real("omega_theta", t.omega_theta, "eps^2 eta_theta - chi_theta (B9)");
  }
  w.real("box_length", t.box_length, "L of the k-grid k = 2 pi n / L, in d_m");
  w.integer("n_modes", t.n_modes, "|n_x|, |n_y| <= n_modes");
  w.real("fd_step", t.fd_step, "relative step of the k_y derivative in Pi (D7)");
  w.entry("noise", toml_string(t.noise), "\"fdt\", \"shear_stress\" or \"fdt+shear_stress\" (/fluctuation)");
  w.real("noise_shear_amplitude", t.noise_shear_amplitude, "shear_stress noise: <s_xy s_xy> = 2 a theta0 eta0");
  w.real("fluctuation_k_step", t.fluctuation_k_step, "k_y step along a sheared wave vector / |k|");
  w.entry("file", toml_string(t.file), "output file in output.dir");
}

}  // namespace

std::string resolved_toml(const Params& p) {
  Writer w;
  w.line("# sheardem resolved deck: every input with the value this run used.");
  w.line(fmt::format("# From: {}", one_line(p.source)));
  w.line("# Units: mass m = 1, mean diameter d_m = 1, time t_m = eta_n / k_n.");
  w.line("# The [*.derived] tables are checks: reading this deck verifies them (relative 1e-12).");
  write_system(w, p.system);
  write_contact(w, p.contact);
  write_shear(w, p.shear);
  write_run(w, p.run);
  write_output(w, p.output);
  // [spectrum]: written here by the spectrum stage
  write_spectrum(w, p.spectrum);
  // [theory]: written here by the theory stage
  write_theory(w, p.theory);
  return w.text();
}

}  // namespace sheardem
