#include "theory/stage.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/constants.hpp"
#include "core/steady_state.hpp"
#include "deck/deck.hpp"
#include "deck/resolved_attr.hpp"
#include "io/atomic_write.hpp"
#include "io/format_check.hpp"
#include "io/timeseries.hpp"
#include "theory/maps.hpp"
#include "theory/modes.hpp"

namespace sheardem::theory {

namespace {

void write_modes(io::H5File& f, const std::string& g, const ModeMaps& m, std::size_t side,
                 const char* construction) {
  f.create_group(g);
  f.write_attr(g, "construction", construction);
  f.write_attr(g, "gauge", "paper: (Psi0^-1(k) psi^(l))_l = 1 with Psi0 of (D4)");
  f.write_attr(g, "labels", "continued over the grid from the ring |n|_inf = 1 (labelled by the "
                            "paper basis there) by eigenvector overlap (docs/theory.md)");
  for (int l = 0; l < 4; ++l) {
    f.write_2d(fmt::format("{}/E{}", g, l + 1), m.E[l], side, side);
    f.write_2d(fmt::format("{}/lambda{}_re", g, l + 1), m.lambda_re[l], side, side);
    f.write_2d(fmt::format("{}/lambda{}_im", g, l + 1), m.lambda_im[l], side, side);
  }
}
}

// mu_c of option B from a simulation: the steady macroscopic friction sigma_xy / p of a sheardem
// run (the mean over the second half of the run in strain, as the run summary reports it).
MuC fitted_mu_c(const std::string& from, double shift_se) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& why) {
    return std::invalid_argument(fmt::format("theory.mu_c_from = \"{}\": {}", from, why));
  };
  std::error_code ec;
  if (!fs::exists(from, ec)) throw fail("no such file or folder (relative paths are from the working directory)");
  const std::string path = fs::is_directory(from, ec) ? (fs::path(from) / "timeseries.h5").string() : from;
  if (!fs::exists(path, ec)) throw fail("no timeseries.h5 in this folder (not a sheardem run folder, or not run yet)");
  const io::TimeSeries ts = [&] {
    try {
      return io::read_timeseries(path);
    } catch (const std::exception& e) {
      throw fail(fmt::format("{} is not a readable sheardem time series ({})", path, e.what()));
    }
  }();
  for (const char* col : {"strain", "friction"})
    if (std::find(ts.names.begin(), ts.names.end(), col) == ts.names.end())
      throw fail(fmt::format("{} has no column '{}' (a sheardem run's timeseries.h5 has strain and friction)", path, col));
  const Window w = steady_window(ts.column("strain"));
  if (w.count == 0) throw fail(fmt::format("{} has no rows in the steady window", path));
  const MeanError m = block_mean(ts.column("friction"), w);
  if (!std::isfinite(m.mean) || !(m.mean >= 0))
    throw fail(fmt::format("{}: steady sigma_xy / p = {} is not a friction coefficient (>= 0)", path, m.mean));
  if (shift_se != 0 && !(m.error > 0))
    throw fail(fmt::format("{}: {} rows in the steady window give no standard error (10 blocks need >= 10 rows), "
                           "so mu_c_shift_se = {} has nothing to shift by", path, w.count, shift_se));
  MuC r;
  r.mean = m.mean, r.se = m.error, r.shift_se = shift_se;
  r.value = m.mean + shift_se * m.error;
  if (!(r.value >= 0))
    throw fail(fmt::format("mu_c = {} + ({}) x {} = {} < 0", m.mean, shift_se, m.error, r.value));
  r.strain_lo = w.lo, r.strain_hi = w.hi;
  r.rows = static_cast<std::int64_t>(w.count);
  r.source = path;
  return r;
}

MuC mu_c_of(const TheoryParams& t) {
  if (!t.mu_c_from.empty()) return fitted_mu_c(t.mu_c_from, t.mu_c_shift_se);
  MuC r;
  r.value = r.mean = t.mu_c;
  r.source = "deck";
  return r;
}

ClosureSpec closure_spec(const Params& p) {
  ClosureSpec c;
  c.kinetic = kinetic_from_name(p.theory.closure);
  c.contact = contact_from_name(p.theory.contact);
  c.e_n = p.contact.e_n;
  c.k_n = p.contact.k_n;
  c.a0_over_kn = p.theory.a0_over_kn;
  c.phi_inf = p.theory.phi_inf;
  c.phi_c = p.theory.phi_c;
  c.mu_c = mu_c_of(p.theory).value;
  return c;
}

Coefficients coefficients(const Params& p) {
  const TheoryParams& t = p.theory;
  const ClosureSpec spec = closure_spec(p);
  if (spec.kinetic != Kinetic::given) return homogeneous_coefficients(spec, t.phi0, t.eps, t.theta0);
  Coefficients c;
  c.phi0 = t.phi0, c.eps = t.eps, c.theta0 = t.theta0;
  c.p0 = t.p0, c.p_phi = t.p_phi, c.p_theta = t.p_theta;
  c.eta0 = t.eta0, c.eta_phi = t.eta_phi, c.eta_theta = t.eta_theta;
  c.xi0 = t.xi0, c.kappa0 = t.kappa0;
  c.omega_phi = t.omega_phi, c.omega_theta = t.omega_theta;
  return c;
}

namespace {

// Fig. 6: lambda0^(l) along k = m dk e_x (L0 is isotropic), numerical and small-k; rows m, columns l.
struct RelaxationLine {
  std::vector<double> k, lam_re, lam_im, sk_re, sk_im, tau, tau_sk;
  bool mode1_slowest = true;  // tau_1 the largest at every k
};

RelaxationLine relaxation_line(const Coefficients& c, double dk, std::size_t n) {
  RelaxationLine r;
  r.k.resize(n);
  for (auto* v : {&r.lam_re, &r.lam_im, &r.sk_re, &r.sk_im, &r.tau, &r.tau_sk}) v->resize(4 * n);
  for (std::size_t m = 0; m < n; ++m) {
    const double k = dk * static_cast<double>(m + 1);
    r.k[m] = k;
    const auto num = numerical_L0_modes(c, k, 0);
    const auto ref = small_k_eigenvalues(c, k, 0);
    const auto tn = relaxation_times(num.lambda), tr = relaxation_times(ref);
    for (int l = 0; l < 4; ++l) {
      r.lam_re[4 * m + l] = num.lambda[l].real(), r.lam_im[4 * m + l] = num.lambda[l].imag();
      r.sk_re[4 * m + l] = ref[l].real(), r.sk_im[4 * m + l] = ref[l].imag();
      r.tau[4 * m + l] = tn[l], r.tau_sk[4 * m + l] = tr[l];
    }
    if (!(tn[0] > tn[1] && tn[0] > tn[2] && tn[0] > tn[3])) r.mode1_slowest = false;
  }
  return r;
}

// Fig. 3 b-d: E_l on the lab-frame grid k = 2 pi (n_x, n_y) / L; rows k_y, columns k_x; E[4] the
// leading order of E_1.
struct PaperSpectra {
  std::vector<double> kaxis;
  std::vector<std::vector<double>> E;
};

PaperSpectra paper_spectra(const Coefficients& c, double dk, std::size_t n, double fd_step) {
  PaperSpectra ps;
  const std::size_t side = 2 * n + 1;
  ps.kaxis.resize(side);
  for (std::size_t i = 0; i < side; ++i)
    ps.kaxis[i] = dk * (static_cast<double>(i) - static_cast<double>(n));
  ps.E.assign(5, std::vector<double>(side * side));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t iy = 0; iy < side; ++iy)
    for (std::size_t ix = 0; ix < side; ++ix) {
      const std::size_t at = iy * side + ix;
      const double kx = ps.kaxis[ix], ky = ps.kaxis[iy];
      if (kx == 0 && ky == 0) {
        for (auto& e : ps.E) e[at] = nan;
        continue;
      }
      const auto El = mode_spectra(c, kx, ky, fd_step);
      for (int l = 0; l < 4; ++l) ps.E[l][at] = El[l];
      const Mat4 tab = table_one(c, kx, ky);  // THEORY.md 5: eps^2 [(f2^(1))^2 + 2 (g3^(1))^2]
      ps.E[4][at] = c.eps * c.eps * (std::norm(tab(1, 0)) + 2 * std::pow(tab(2, 0).imag(), 2));
    }
  return ps;
}

void write_closure(io::H5File& f, const ClosureSpec& spec, const MuC& mu_c, const Coefficients& c) {
  f.create_group("/closure");
  f.write_attr("/closure", "kinetic", name_of(spec.kinetic));
  f.write_attr("/closure", "contact", name_of(spec.contact));
  f.write_attr("/closure", "mu_c", spec.mu_c);
  f.write_attr("/closure", "mu_c_source", mu_c.source);
  f.write_attr("/closure", "mu_c_mean", mu_c.mean);
  f.write_attr("/closure", "mu_c_se", mu_c.se);
  f.write_attr("/closure", "mu_c_shift_se", mu_c.shift_se);
  if (mu_c.source != "deck") {
    f.write_attr("/closure", "mu_c_strain_lo", mu_c.strain_lo);
    f.write_attr("/closure", "mu_c_strain_hi", mu_c.strain_hi);
    f.write_attr("/closure", "mu_c_rows", mu_c.rows);
  }
  f.write_attr("/closure", "e_n", spec.e_n);
  f.write_attr("/closure", "k_n", spec.k_n);
  f.write_attr("/closure", "a0", spec.a0_over_kn * spec.k_n);
  f.write_attr("/closure", "phi_inf", spec.phi_inf);
  f.write_attr("/closure", "phi_c", spec.phi_c);
  if (spec.kinetic != Kinetic::given) {
    f.write_attr("/closure", "G", pair_G(c.phi0));
    f.write_attr("/closure", "G_prime", pair_G_prime(c.phi0));
    f.write_attr("/closure", "p_con", p_con(spec, c.phi0));
  }
}

void write_coefficients_and_relaxation(io::H5File& f, const Coefficients& c, const RelaxationLine& r, double dk,
                                       std::size_t n) {
  f.create_group("/coefficients");
  const std::pair<const char*, double> values[] = {
      {"phi0", c.phi0}, {"theta0", c.theta0}, {"eps", c.eps}, {"p0", c.p0},
      {"p_phi", c.p_phi}, {"p_theta", c.p_theta}, {"eta0", c.eta0}, {"eta_phi", c.eta_phi},
      {"eta_theta", c.eta_theta}, {"xi0", c.xi0}, {"kappa0", c.kappa0}, {"chi0", c.chi0},
      {"chi_phi", c.chi_phi}, {"chi_theta", c.chi_theta}, {"omega_phi", c.omega_phi},
      {"omega_theta", c.omega_theta}, {"J", c.J()}, {"A", c.A()}, {"R", c.R()}};
  for (const auto& [name, v] : values) f.write_attr("/coefficients", name, v);
  f.write_attr("/coefficients", "mode1_slowest", static_cast<std::int64_t>(r.mode1_slowest));
  f.write_1d("/relaxation/k", r.k);
  f.write_attr("/relaxation/k", "dk", dk);
  f.write_2d("/relaxation/lambda_re", r.lam_re, n, 4);
  f.write_2d("/relaxation/lambda_im", r.lam_im, n, 4);
  f.write_2d("/relaxation/small_k_re", r.sk_re, n, 4);
  f.write_2d("/relaxation/small_k_im", r.sk_im, n, 4);
  f.write_2d("/relaxation/tau", r.tau, n, 4);
  f.write_2d("/relaxation/tau_small_k", r.tau_sk, n, 4);
}

void write_paper_spectra(io::H5File& f, const PaperSpectra& ps, std::size_t side) {
  f.write_1d("/spectra/kx", ps.kaxis);
  f.write_1d("/spectra/ky", ps.kaxis);
  for (int l = 0; l < 4; ++l) f.write_2d(fmt::format("/spectra/E{}", l + 1), ps.E[l], side, side);
  f.write_2d("/spectra/E1_leading", ps.E[4], side, side);
  f.write_attr("/spectra", "construction",
               "paper: first order on the small-k basis of App. C/D, Eqs. (6)-(8)");
}

// Issue 12: exact modes, first order on the exact L0 basis, fluctuation spectrum, validity.
void write_issue12_maps(io::H5File& f, const TheoryMaps& maps, const TheoryParams& t, const Coefficients& c,
                        const NoiseSpec& noise, const SolverSpec& solver, std::size_t side) {
  write_modes(f, "/exact", maps.exact, side,
              t.omega_block ? "exact eigenvectors of L(k) (B19) at fixed k"
                            : "exact eigenvectors of L0 + eps L1 at fixed k (omega_block = false)");
  f.write_attr("/exact", "omega_block", static_cast<std::int64_t>(t.omega_block));
  f.write_attr("/exact", "max_continuity_residual", maps.exact.max_continuity_residual);
  write_modes(f, "/exact_L0L1", maps.exact_L0L1, side, "exact eigenvectors of L0 + eps L1 at fixed k");
  f.write_attr("/exact_L0L1", "max_continuity_residual", maps.exact_L0L1.max_continuity_residual);
  write_modes(f, "/first_order_exact_L0", maps.first_order_exact_L0, side,
              "first order in eps on the exact L0 eigenbasis, Pi with k_x d/dk_y (B36, D7)");

  const FluctuationMaps& fl = maps.fluctuation;
  f.create_group("/fluctuation");
  f.write_2d("/fluctuation/E", fl.E, side, side);
  f.write_2d("/fluctuation/steps", fl.steps, side, side);
  f.write_attr("/fluctuation", "noise", name_of(noise.model));
  f.write_attr("/fluctuation", "noise_description", description_of(noise.model));
  f.write_attr("/fluctuation", "noise_shear_amplitude", noise.shear_amplitude);
  f.write_attr("/fluctuation", "operator", t.omega_block ? "L (B19) along k_y(t) = k_y0 - eps k_x t"
                                                         : "L0 + eps L1 (omega block off) along k_y(t) = k_y0 - eps k_x t");
  f.write_attr("/fluctuation", "omega_block", static_cast<std::int64_t>(t.omega_block));
  f.write_attr("/fluctuation", "E_equipartition", t.box_length * t.box_length * c.theta0);
  f.write_attr("/fluctuation", "k_step", solver.k_step);
  f.write_attr("/fluctuation", "unconverged", fl.unconverged);

  const ValidityMaps& v = maps.validity;
  f.create_group("/validity");
  f.write_attr("/validity", "k_exceptional", v.k_exceptional);
  f.write_attr("/validity", "k_exceptional_numerical", v.k_exceptional_numerical);
  f.write_attr("/validity", "P", v.P);
  f.write_attr("/validity", "max_eps_a", v.max_eps_a);
  f.write_attr("/validity", "max_eps_a_exact_L0", v.max_eps_a_exact_L0);
  f.write_attr("/validity", "max_continuity_residual_paper", v.max_continuity_paper);
  f.write_2d("/validity/eps_a", v.eps_a_paper, side, side);
  f.write_2d("/validity/growing", v.growing, side, side);
  f.write_2d("/validity/growing_L0L1", v.growing_L0L1, side, side);
  f.write_2d("/validity/merge12", v.merge12, side, side);
  f.write_2d("/validity/merge12_L0L1", v.merge12_L0L1, side, side);
}

}  // namespace

StageSummary run_theory_stage(const Params& p) {
  StageSummary out;
  const Coefficients c = coefficients(p);
  out.coef = c;
  const ClosureSpec spec = closure_spec(p);
  const TheoryParams& t = p.theory;
  out.mu_c = mu_c_of(t);
  const double dk = 2 * kPi / t.box_length;
  const auto n = static_cast<std::size_t>(t.n_modes);
  const std::size_t side = 2 * n + 1;
  const RelaxationLine line = relaxation_line(c, dk, n);
  out.mode1_slowest = line.mode1_slowest;
  const PaperSpectra paper = paper_spectra(c, dk, n, t.fd_step);

  const NoiseSpec noise{noise_from_name(t.noise), t.noise_shear_amplitude};
  SolverSpec solver;
  solver.k_step = t.fluctuation_k_step;
  solver.omega_block = t.omega_block;
  const TheoryMaps maps = theory_maps(c, dk, static_cast<int>(n), t.fd_step, noise, solver, t.box_length);
  out.k_exceptional = maps.validity.k_exceptional;
  out.k_exceptional_numerical = maps.validity.k_exceptional_numerical;
  out.fluctuation_unconverged = maps.fluctuation.unconverged;

  std::filesystem::create_directories(p.output.dir);
  out.path = (std::filesystem::path(p.output.dir) / t.file).string();
  const std::string deck = resolved_toml(p);
  io::write_hdf5_atomically(out.path, [&](io::H5File& f) {
    io::write_format_attrs(f, "sheardem-theory", 1);
    f.write_attr("/", "stage", "theory");
    f.write_attr("/", deck::kResolvedDeckAttr, deck);
    write_closure(f, spec, out.mu_c, c);
    write_coefficients_and_relaxation(f, c, line, dk, n);
    write_paper_spectra(f, paper, side);
    write_issue12_maps(f, maps, t, c, noise, solver, side);
  });
  return out;
}

}  // namespace sheardem::theory
