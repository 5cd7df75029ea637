#include "io/frame.hpp"

#include <fmt/format.h>

#include "io/hdf5_file.hpp"

namespace sheardem::io {

void write_frame(H5File& f, const Frame& frame, std::size_t n) {
  f.write_attr("/", "step", frame.step);
  f.write_attr("/", "time", frame.time);
  f.write_attr("/", "strain", frame.strain);
  f.write_attr("/", "lees_edwards_offset", frame.le_offset);
  f.write_attr("/", "box_length", frame.box_length);
  f.write_attr("/", "n_particles", static_cast<std::int64_t>(n));
}

std::size_t read_frame(const H5File& f, Frame& frame) {
  frame.step = f.read_attr<std::int64_t>("/", "step");
  frame.time = f.read_attr<double>("/", "time");
  frame.strain = f.read_attr<double>("/", "strain");
  frame.le_offset = f.read_attr<double>("/", "lees_edwards_offset");
  frame.box_length = f.read_attr<double>("/", "box_length");
  const auto n = f.read_attr<std::int64_t>("/", "n_particles");
  if (n < 0) hdf5_fail(f.path(), "/@n_particles", fmt::format("negative ({})", n));
  return static_cast<std::size_t>(n);
}

}  // namespace sheardem::io
