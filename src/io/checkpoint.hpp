// checkpoint.h5 (+ checkpoint.h5.prev): everything a bitwise-identical restart needs -- state,
// forces of the current step, RNG state, tangential-spring contact history, per-particle and
// global accumulators. Doubles round-trip bit for bit. Layout: docs/output-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "system/fields.hpp"

namespace sheardem::io {

inline constexpr const char* kCheckpointFormat = "sheardem-checkpoint";
// 2: /spectrum (the in-situ spectrum's accumulators). Version 1 files are still read (no spectrum).
inline constexpr std::int64_t kCheckpointFormatVersion = 2;

struct Checkpoint {
  std::int64_t step = 0;
  double time = 0, strain = 0, le_offset = 0, box_length = 0;
  std::vector<std::uint64_t> rng_state;  // the generator's words (xoshiro256: 4), any length
  // Per particle, all of length N = id.size() (times the components), in the simulator's
  // current order: the fields the table (system/fields.hpp) marks checkpointed, by their member
  // names (id, species, diameter, x, y, vx, vy, omega, fx, fy, torque; the forces at `step`).
#define SHEARDEM_CHECKPOINT_MEMBER(member, T, comps, R, C, ...) \
  SHEARDEM_IF_FLAG(C, std::vector<T> member;)
  SHEARDEM_PARTICLE_FIELDS(SHEARDEM_CHECKPOINT_MEMBER)
#undef SHEARDEM_CHECKPOINT_MEMBER
  std::map<std::string, std::vector<double>> particle_accumulators;  // name -> N values
  // Contact history, one entry per ordered pair (global ids), all of length M.
  std::vector<std::uint64_t> contact_i, contact_j;
  std::vector<double> spring_x, spring_y;  // tangential spring of pair (contact_i, contact_j)
  std::map<std::string, double> scalars;   // shear work, dissipations, ...
  std::string deck;                        // resolved deck text (TOML)
  // The in-situ spectrum's accumulators and settings (InSituSpectrum::state()), name -> values,
  // under /spectrum; empty when the run has none (and in version 1 files, which cannot hold it).
  std::map<std::string, std::vector<double>> spectrum;
  // Written as kCheckpointFormatVersion whatever it holds; read back from the file.
  std::int64_t format_version = kCheckpointFormatVersion;

  std::size_t size() const { return id.size(); }
  std::size_t contacts() const { return contact_i.size(); }
};

// Atomic write with rotation: "<path>" -> "<path>.prev", then the new file -> "<path>"
// (order and kill safety: atomic_write.hpp). Throws std::invalid_argument if array lengths
// disagree or a name is not usable as an HDF5 link name.
void write_checkpoint(const std::string& path, const Checkpoint& c);

// Reads "<path>"; if it is missing or unreadable (truncated, garbage, wrong format), says so on
// stderr and reads "<path>.prev". Throws std::runtime_error naming both files and both reasons
// when neither is usable.
Checkpoint read_checkpoint(const std::string& path);

// Reads exactly one file, no fallback (std::runtime_error with the file and object on failure).
Checkpoint read_checkpoint_file(const std::string& path);

}  // namespace sheardem::io
