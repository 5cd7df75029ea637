// The columns of timeseries.h5 from the reduced Totals. Stresses are per unit area (the 2D box
// area L^2), in units of m / t_m^2 (divide by k_n for the paper's units); P is the pressure
// tensor (positive in compression), shear_stress = -(P_xy + P_yx) / 2 > 0 under positive shear.
#pragma once
#include <string>
#include <vector>

#include "kernels/observables.hpp"

namespace sheardem {

struct RowContext {
  double step, time, strain, le_offset, area, n, rebuilds;
  double work, diss_n, diss_t, diss_s, kinetic0, elastic0;  // budget since the start of shear
};

// One column of a row: its name in timeseries.h5, its unit, its value.
struct Column {
  const char* name;
  const char* unit;
  double value;
};

// The one table of the time series: every column's name, unit and formula, in file order.
inline std::vector<Column> timeseries_table(const Totals& t, const RowContext& c) {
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
  const char* stress = "m / t_m^2";
  const char* energy = "m d_m^2 / t_m^2";
  return {{"step", "1", c.step},
          {"time", "t_m", c.time},
          {"strain", "1", c.strain},
          {"le_offset", "d_m", c.le_offset},
          {"pressure", stress, p},
          {"pressure_kinetic", stress, p_kin},
          {"pressure_contact", stress, p_con},
          {"shear_stress", stress, s},
          {"shear_stress_kinetic", stress, s_kin},
          {"shear_stress_contact", stress, s_con},
          {"pxx", stress, kxx + cxx},
          {"pxy", stress, kxy + cxy},
          {"pyx", stress, kxy + cyx},
          {"pyy", stress, kyy + cyy},
          {"friction", "1", p != 0.0 ? s / p : 0.0},
          {"temperature", "m d_m^2 / t_m^2", 0.5 * (t.mcxx + t.mcyy) / c.n},
          {"temperature_rot", "m d_m^2 / t_m^2", t_rot},
          {"mean_spin", "1 / t_m", mean_spin},
          {"coordination", "1", 2.0 * t.contacts / c.n},
          {"sliding_fraction", "1", t.contacts > 0 ? t.sliding / t.contacts : 0.0},
          {"kinetic_energy", energy, kinetic},
          {"elastic_energy", energy, elastic},
          {"shear_work", energy, c.work},
          {"diss_normal", energy, c.diss_n},
          {"diss_tangential", energy, c.diss_t},
          {"diss_sliding", energy, c.diss_s},
          {"energy_residual", energy, residual},
          {"rebuilds", "1", c.rebuilds}};
}

// The column names, from the table itself (evaluated once on an empty row).
inline const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> names = [] {
    RowContext c{};
    c.area = c.n = 1.0;
    std::vector<std::string> out;
    for (const Column& col : timeseries_table(Totals{}, c)) out.emplace_back(col.name);
    return out;
  }();
  return names;
}

inline std::vector<double> timeseries_row(const Totals& t, const RowContext& c) {
  std::vector<double> out;
  for (const Column& col : timeseries_table(t, c)) out.push_back(col.value);
  return out;
}

}  // namespace sheardem
