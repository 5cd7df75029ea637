// The resolved parameters of one run: what a deck says after defaults, derivations and
// validation. Plain data, no Kokkos, so the deck parser builds and fuzzes on its own.
// Units throughout: mass m = 1, mean diameter d_m = 1, time t_m = eta_n / k_n (paper, Sec. II).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace sheardem {

struct SystemParams {
  std::int64_t n_particles = 2048;  // N, even: 50:50 mixture
  double phi = 0.84;                // area fraction phi0 = sum(pi d_i^2 / 4) / L^2
  double diameter_ratio = 1.4;      // d_large / d_small
  std::uint64_t seed = 1;           // initial configuration (host generator, same on every backend)
  std::int64_t relax_steps = 20000; // max steepest-descent iterations on the initial overlaps
  double relax_overlap = 0.05;      // stop relaxing when max overlap / d_m < this
  // derived
  double d_small = 0, d_large = 0;  // d_m (mean) = 1: d_small = 2 / (1 + ratio)
  double box_length = 0;            // L
};

struct ContactParams {
  double e_n = 0.7;         // normal restitution (gives k_n, eta_n with t_m)
  double t_m = 1.0;         // time unit eta_n / k_n
  double k_n = 0, eta_n = 0;  // derived from (e_n, t_m), or given instead of them
  double kt_over_kn = 1.0;    // k_t / k_n (paper: 1)
  double etat_over_etan = 1.0;// eta_t / eta_n (paper: 1)
  double mu = 0.5;          // Coulomb friction coefficient; 0 = frictionless
  bool rotation = true;     // integrate spins
  std::string law = "hooke";   // "hooke" (linear, the paper's) or "hertz" (Hertz-Mindlin, Tsuji damping)
  double hertz_overlap = 0.01; // hertz: the overlap (in d_m) where two mean disks have the stiffness k_n
  // derived
  double k_t = 0, eta_t = 0;
  double k_hertz = 0, alpha_tsuji = 0;  // hertz: F_n = k_hertz sqrt(R_eff xi) xi; Tsuji's alpha(e_n)
  bool given_stiffness = false;  // true when the deck gave (k_n, eta_n)
};

struct ShearParams {
  double rate = 2.5e-5;  // gammadot in 1/t_m
  bool sllod = false;    // add -gammadot * c_y to the x equation of the peculiar velocity
};

struct RunParams {
  double dt = 4e-3;          // time step in t_m
  double strain = 2.0;       // total strain to reach (used when steps == 0)
  std::int64_t steps = 0;    // number of steps; 0: derived from strain / (rate * dt)
  double skin = 0.3;         // Verlet skin in d_m
  std::int64_t reorder_every = 50;  // spatial reordering every this many neighbour rebuilds (0: never)
  double progress_seconds = 5.0;    // progress line interval on stderr (0: off)
  std::string backend = "default";  // "default", "serial", "openmp", "cuda"
  // derived
  double dt_max = 0;         // stability bound (src/physics/spring_dashpot.hpp)
  bool given_steps = false;  // true when the deck gave steps > 0 (strain = rate * dt * steps then)
};

struct OutputParams {
  std::string dir = "out";
  std::int64_t timeseries_every = 0;  // steps between time-series rows; 0: auto (~2000 rows)
  std::int64_t snapshot_every = 0;    // steps between snapshots; 0: none
  std::vector<double> snapshot_strains;  // extra snapshots at these strains
  std::int64_t checkpoint_every = 0;  // steps between checkpoints; 0: auto (~10 per run)
  bool energy_budget = true;          // accumulate shear work and dissipation every step
};

// [spectrum]: SpectrumParams here (spectrum stage)
struct SpectrumParams {
  bool enabled = false;        // sample E(k) in-situ during the run
  std::int64_t grid = 64;      // k-grid points per axis (even); k_max = pi grid / L
  std::string method = "fast"; // "fast" (NUFFT) or "exact" (direct sum)
  double tolerance = 1e-6;     // requested relative error of the fast path
  double strain_min = 1.0;     // sample in strain_min <= strain <= strain_max (paper: 1 < strain < 2)
  double strain_max = 2.0;
  std::int64_t every = 0;      // steps between samples; 0: auto (~100 samples in the window)
  std::string file = "spectrum.h5";  // written into output.dir
  std::vector<double> band_edges = {0.5, 1.5};  // k d_m: large < e0 <= meso < e1 <= grain
};
// [theory]: TheoryParams here (theory stage)
// The continuum-model closure and k-grid of `sheardem theory` (docs/theory.md). phi0, eps and
// box_length default to system.phi, shear.rate (eps = gammadot t_m) and system.box_length, so a
// simulation's resolved deck gives the theory of that run.
struct TheoryParams {
  std::string closure = "jenkins_richman";  // kinetic part: "jenkins_richman", "garzo_dufty", "given"
  std::string contact = "none";             // contact part: "none" (option A), "frictional" (B)
  double mu_c = 0.3;         // option B: eta_con = mu_c p_con / eps
  std::string mu_c_from;     // a sheardem run (folder or timeseries.h5): mu_c = its steady sigma_xy / p
  double mu_c_shift_se = 0;  // with mu_c_from: mu_c = mean + shift * SE (the theory band)
  bool omega_block = true;   // /exact and /fluctuation: full L (B19); false: L0 + eps L1
  double phi0 = 0;           // homogeneous area fraction (derived default: system.phi)
  double eps = 0;            // scaled shear rate gammadot t_m (derived default: shear.rate)
  double theta0 = 0;         // homogeneous temperature; 0: from eps^2 eta = chi
  double a0_over_kn = 3.25e-2, phi_inf = 0.9, phi_c = 0.8;  // p_con (paper, Sec. III)
  // closure = "given": the coefficients of L(k) themselves (B4-B9), unscaled
  double p0 = 0, p_phi = 0, p_theta = 0, eta0 = 0, eta_phi = 0, eta_theta = 0, xi0 = 0,
         kappa0 = 0, omega_phi = 0, omega_theta = 0;
  double box_length = 0;     // L of the lab-frame k-grid k = 2 pi n / L (default: system.box_length)
  std::int64_t n_modes = 32; // |n_x|, |n_y| <= n_modes
  double fd_step = 1e-5;     // relative step of the k_y derivative in Pi (D7)
  // /fluctuation: noise of the linearised fluctuating hydrodynamics (src/theory/fluctuation.hpp)
  std::string noise = "fdt";        // "fdt", "shear_stress" or "fdt+shear_stress"
  double noise_shear_amplitude = 1; // shear_stress: <s_xy s_xy> = 2 a theta0 eta0
  double fluctuation_k_step = 0.05; // step of k_y along a sheared wave vector, relative to |k|
  std::string file = "theory.h5";  // written into output.dir
};

struct Params {
  std::string source;  // the deck file it came from
  SystemParams system;
  ContactParams contact;
  ShearParams shear;
  RunParams run;
  OutputParams output;
  // [spectrum]: member here
  SpectrumParams spectrum;
  // [theory]: member here
  TheoryParams theory;
};

}  // namespace sheardem
