// snapshot_*.h5: one configuration for analysis and visualisation, with an XDMF sidecar
// (<name>.xmf) so ParaView opens it directly, and a collection .xmf that plays a list of
// snapshots as an animation. Not for restarting (see checkpoint.hpp). Layout:
// docs/output-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/frame.hpp"
#include "system/fields.hpp"

namespace sheardem::io {

inline constexpr const char* kSnapshotFormat = "sheardem-snapshot";
inline constexpr std::int64_t kSnapshotFormatVersion = 1;

struct Snapshot : Frame {  // the header: step, time, strain, le_offset, box_length (frame.hpp)
  // Per particle, of length N = id.size(): the fields the table (system/fields.hpp) marks
  // snapshot, by their member names (id, species, diameter, x, y, vx, vy, omega; vx, vy the
  // nonaffine velocity v - gammadot * y * e_x, omega the spin).
#define SHEARDEM_SNAPSHOT_MEMBER(member, T, comps, R, C, S, ...) \
  SHEARDEM_IF_FLAG(S, std::vector<T> member;)
  SHEARDEM_PARTICLE_FIELDS(SHEARDEM_SNAPSHOT_MEMBER)
#undef SHEARDEM_SNAPSHOT_MEMBER
  std::string deck;            // resolved deck text (TOML)
  std::size_t size() const { return id.size(); }
};

// Writes <path> atomically (throws std::invalid_argument if the arrays differ in length), then
// the sidecar xdmf_sidecar_path(path), which references the .h5 by its file name only, so the
// pair can be moved together.
void write_snapshot(const std::string& path, const Snapshot& s);
Snapshot read_snapshot(const std::string& path);

// "<path without .h5>.xmf" ("<path>.xmf" when path does not end in .h5).
std::string xdmf_sidecar_path(const std::string& h5_path);

// A temporal collection of snapshots: (time, .h5 file name relative to the .xmf's directory).
// Reads n_particles from each file; throws if one is missing or not a snapshot.
void write_snapshot_collection(const std::string& xmf_path,
                               const std::vector<std::pair<double, std::string>>& snapshots);

}  // namespace sheardem::io
