#include "deck/schema.hpp"

#include <algorithm>

namespace sheardem::deck {

const std::vector<SectionSchema>& schema() {
  // One entry per deck section: its input keys and the keys of its [name.derived] table. A key
  // not listed here is unknown (with a suggestion). deck.cpp reads them into Params and
  // resolved.cpp writes them back; [sweep] fills no Params (src/sweep/ reads it).
  static const std::vector<SectionSchema> sections = {
      {"system",
       {"n_particles", "phi", "diameter_ratio", "seed", "relax_steps", "relax_overlap"},
       {"d_small", "d_large", "box_length"}},
      {"contact",
       {"e_n", "t_m", "k_n", "eta_n", "kt_over_kn", "etat_over_etan", "mu", "rotation"},
       {"k_n", "eta_n", "e_n", "t_m", "k_t", "eta_t"}},
      {"shear", {"rate", "sllod"}, {}},
      {"run",
       {"dt", "strain", "steps", "skin", "reorder_every", "progress_seconds", "backend"},
       {"dt_max", "steps", "strain"}},
      {"output",
       {"dir", "timeseries_every", "snapshot_every", "snapshot_strains", "checkpoint_every",
        "energy_budget"},
       {}},
      {"spectrum",  // [spectrum]: keys here
       {"enabled", "grid", "k_max", "method", "tolerance", "strain_min", "strain_max", "every", "file"},
       {}},
      {"theory",  // [theory]: keys here
       {"closure", "contact", "mu_c", "mu_c_from", "mu_c_shift_se", "omega_block", "phi0", "eps", "theta0", "a0_over_kn", "phi_inf", "phi_c",
        "p0", "p_phi", "p_theta", "eta0", "eta_phi", "eta_theta", "xi0", "kappa0", "omega_phi",
        "omega_theta", "box_length", "n_modes", "fd_step", "noise", "noise_shear_amplitude",
        "fluctuation_k_step", "file"},
       {}},
      {"sweep",  // [sweep]: "section.key" = [values], seeds, jobs; checked by src/sweep/, no Params
       {"seeds", "jobs"},
       {}},
  };
  return sections;
}

const SectionSchema* find_section(std::string_view name) {
  for (const auto& s : schema())
    if (s.name == name) return &s;
  return nullptr;
}

bool contains(const std::vector<std::string_view>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace sheardem::deck
