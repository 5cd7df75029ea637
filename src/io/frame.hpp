// The frame header a snapshot and a checkpoint share: the clock and the box of one configuration,
// the root attributes step, time, strain, lees_edwards_offset, box_length and n_particles
// (docs/output-format.md). Its checks are check_frame (frame_check.hpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace sheardem::io {

class H5File;

struct Frame {
  std::int64_t step = 0;
  double time = 0;        // t_m
  double strain = 0;      // accumulated shear strain gammadot * t
  double le_offset = 0;   // Lees-Edwards image offset in x, in [0, box_length)
  double box_length = 0;  // L, d_m
};

// The header's attributes on "/", then n_particles = n.
void write_frame(H5File& f, const Frame& frame, std::size_t n);

// Reads the header into `frame`; returns n_particles (FileError naming /@n_particles when negative).
std::size_t read_frame(const H5File& f, Frame& frame);

}  // namespace sheardem::io
