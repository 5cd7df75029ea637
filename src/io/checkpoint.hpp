// checkpoint.h5 (+ checkpoint.h5.prev): everything a bitwise-identical restart needs -- state,
// forces of the current step, RNG state, tangential-spring contact history, per-particle and
// global accumulators. Doubles round-trip bit for bit. Layout: docs/output-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/frame.hpp"
#include "system/fields.hpp"

namespace sheardem::io {

inline constexpr const char* kCheckpointFormat = "sheardem-checkpoint";
// 2: /spectrum (the in-situ spectrum's accumulators). Version 1 files are still read (no spectrum).
inline constexpr std::int64_t kCheckpointFormatVersion = 2;

// The global scalars a checkpoint must hold (/scalars attributes; the restart reads each).
inline constexpr const char* kCheckpointScalars[] = {"shear_work", "diss_normal", "diss_tangential", "diss_sliding",
                                                     "kinetic0",   "elastic0",    "rebuilds"};
// Most tangential springs one particle may carry in a file (a disk touches at most ~10 others in
// these packings; the restart sizes its history rows by the largest count).
inline constexpr std::size_t kMaxSpringsPerParticle = 64;

struct Checkpoint : Frame {  // the header: step, time, strain, le_offset, box_length (frame.hpp)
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
// stderr and reads "<path>.prev". `accept` (if given) is called on each file's contents with its
// path and may reject it by throwing FileError (the caller's checks: a clock the deck cannot have
// produced); any other exception it throws passes through (a deck problem: no fallback). Throws
// FileError naming both files and both reasons when neither is usable. `used` (if given)
// receives the file that was read.
using CheckpointCheck = std::function<void(const Checkpoint&, const std::string& file)>;
Checkpoint read_checkpoint(const std::string& path, std::string* used = nullptr, const CheckpointCheck& accept = {});

// Reads exactly one file, no fallback, and checks its contents (FileError naming the file, the
// dataset or attribute, the index and the value): finite state, positive diameters, species 0 or
// 1, ids unique in 0..N-1, positions and offset in [0, L), contacts naming two different existing
// particles at most once with finite springs, every scalar of kCheckpointScalars present and
// finite, a 4-word nonzero generator state, finite spectrum accumulators.
Checkpoint read_checkpoint_file(const std::string& path);

}  // namespace sheardem::io
