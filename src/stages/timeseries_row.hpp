// The columns of timeseries.h5 from the reduced Totals. Stresses are per unit area (the 2D box
// area L^2), in units of m / t_m^2 (divide by k_n for the paper's units); P is the pressure
// tensor (positive in compression), shear_stress = -(P_xy + P_yx) / 2 > 0 under positive shear.
#pragma once
#include <string>
#include <vector>

#include "kernels/observables.hpp"

namespace sheardem {

inline const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> names = {
      "step", "time", "strain", "le_offset",
      "pressure", "pressure_kinetic", "pressure_contact",
      "shear_stress", "shear_stress_kinetic", "shear_stress_contact",
      "pxx", "pxy", "pyx", "pyy", "friction",
      "temperature", "temperature_rot", "mean_spin",
      "coordination", "sliding_fraction",
      "kinetic_energy", "elastic_energy",
      "shear_work", "diss_normal", "diss_tangential", "diss_sliding", "energy_residual",
      "rebuilds"};
  return names;
}

struct RowContext {
  double step, time, strain, le_offset, area, n, rebuilds;
  double work, diss_n, diss_t, diss_s, kinetic0, elastic0;  // budget since the start of shear
};

inline std::vector<double> timeseries_row(const Totals& t, const RowContext& c) {
  const double A = c.area;
  const double kxx = t.mcxx / A, kxy = t.mcxy / A, kyy = t.mcyy / A;
  const double cxx = t.pxx / A, cxy = t.pxy / A, cyx = t.pyx / A, cyy = t.pyy / A;
  const double p_kin = 0.5 * (kxx + kyy), p_con = 0.5 * (cxx + cyy);
  const double s_kin = -kxy, s_con = -0.5 * (cxy + cyx);
  const double p = p_kin + p_con, s = s_kin + s_con;
  const double mean_spin = t.spin / c.n;
  // rotational temperature about the mean spin: sum I (w - <w>)^2 / (2N)
  const double t_rot = 0.5 * (t.iww - 2.0 * mean_spin * t.iw + mean_spin * mean_spin * t.inertia) / c.n;
  const double kinetic = 0.5 * (t.mcxx + t.mcyy + t.iww);
  const double elastic = t.elastic_n + t.elastic_t;
  const double residual = c.work - (kinetic - c.kinetic0) - (elastic - c.elastic0) - c.diss_n - c.diss_t;
  return {c.step, c.time, c.strain, c.le_offset,
          p, p_kin, p_con,
          s, s_kin, s_con,
          kxx + cxx, kxy + cxy, kxy + cyx, kyy + cyy, p != 0.0 ? s / p : 0.0,
          0.5 * (t.mcxx + t.mcyy) / c.n, t_rot, mean_spin,
          2.0 * t.contacts / c.n, t.contacts > 0 ? t.sliding / t.contacts : 0.0,
          kinetic, elastic,
          c.work, c.diss_n, c.diss_t, c.diss_s, residual,
          c.rebuilds};
}

}  // namespace sheardem
