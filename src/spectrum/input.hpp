// Configurations for `sheardem spectrum` (docs/spectrum.md): sheardem snapshots and LAMMPS text
// dumps (`dump custom` with id x y vx vy, orthogonal or triclinic box with the xy tilt). Host only.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sheardem::spectrum {

struct Frame {
  std::string source;       // "<file>" or "<file>: timestep <n>"
  std::int64_t step = 0;
  double strain = -1;       // < 0: unknown (LAMMPS)
  double L = 0;             // square box side
  double offset = 0;        // Lees-Edwards offset in [0, L)
  std::vector<double> x, y; // wrapped into [0, L)^2 (Box::wrap)
  std::vector<double> vx, vy;  // nonaffine velocities
  double rate = 0;          // LAMMPS: the shear rate removed (given or fitted)
  double mean_vx = 0, mean_vy = 0;  // LAMMPS: the uniform part removed
  int size() const { return int(x.size()); }
};

// Every frame of a LAMMPS dump, velocities as stored (call remove_mean_flow).
std::vector<Frame> read_lammps_dump(const std::string& path);

// c_x = v_x - a - rate y, c_y = v_y - <v_y>; rate given, or fitted with a by least squares.
void remove_mean_flow(Frame& f, std::optional<double> rate);

// A sheardem snapshot (velocities are already nonaffine).
Frame read_sheardem_snapshot(const std::string& path);

// true when the file starts with the HDF5 signature.
bool is_hdf5(const std::string& path);

}  // namespace sheardem::spectrum
