// The checks a snapshot and a checkpoint share (io-internal): the frame header (step, time,
// strain, Lees-Edwards offset, L) and the per-particle fields both carry (ids, species,
// diameters, positions, velocities, spins). FileError on the first failure, naming the file, the
// dataset (as `name(member)` spells it in that file) and the index.
#pragma once
#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/file_check.hpp"
#include "io/frame.hpp"

namespace sheardem::io {

// Largest step a double counts exactly (2^53): beyond it the strain cannot be step * dgamma.
inline constexpr double kMaxStep = 9007199254740992.0;

inline void check_frame_header(const FileCheck& k, const Frame& h) {
  k.in_range("/@step", double(h.step), 0, kMaxStep);
  k.in_range("/@time", h.time, 0, 1e300);
  k.finite("/@strain", h.strain);
  k.positive("/@box_length", h.box_length);
  // [0, L): the box keeps the offset and the positions there (system/box.hpp)
  if (!(h.le_offset >= 0 && h.le_offset < h.box_length))
    k.fail_value("/@lees_edwards_offset", h.le_offset, fmt::format("0 <= offset < L = {}", h.box_length));
}

// The header, then the fields; File is a Snapshot or a Checkpoint.
template <class File, class Name>
void check_frame(const FileCheck& k, const File& s, Name&& name) {
  check_frame_header(k, s);
  const double L = s.box_length, n = double(s.size());
  if (s.size() == 0) k.fail("/@n_particles", "0 particles (allowed: 1 or more)");
  std::vector<char> seen(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint64_t id = s.id[i];
    if (double(id) >= n) k.fail_value(name("id"), i, double(id), fmt::format("ids 0 to N - 1 = {}", s.size() - 1));
    if (seen[id]++) k.fail(fmt::format("{}[{}]", name("id"), i), fmt::format("id {} appears twice (ids are unique)", id));
  }
  k.in_range(name("species"), s.species, 0, 1);
  k.positive(name("diameter"), s.diameter);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.x[i] >= 0 && s.x[i] < L)) k.fail_value(name("x"), i, s.x[i], fmt::format("0 <= x < L = {}", L));
    if (!(s.y[i] >= 0 && s.y[i] < L)) k.fail_value(name("y"), i, s.y[i], fmt::format("0 <= y < L = {}", L));
  }
  k.finite(name("vx"), s.vx);
  k.finite(name("vy"), s.vy);
  k.finite(name("omega"), s.omega);
}

}  // namespace sheardem::io
