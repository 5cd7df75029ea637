#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <stdexcept>
#include <utility>

#include "deck/resolved_attr.hpp"
#include "io/atomic_write.hpp"
#include "io/file_check.hpp"
#include "io/format_check.hpp"
#include "io/frame_check.hpp"
#include "io/hdf5_file.hpp"

namespace sheardem::io {
namespace {

// Per-particle datasets: /particles/<member> for every field the table marks checkpointed, of
// N rows (N x components values), in table order (one loop for write, read and validation).
template <class Fn>
void for_each_checkpoint_field(Fn&& fn) {
  for_each_field([&](auto f) {
    if constexpr (decltype(f)::checkpointed) fn(f);
  });
}

std::string particle_dataset(const char* member) { return std::string("/particles/") + member; }

template <class T>
void check_length(const std::vector<T>& v, const std::string& name, std::size_t n, const char* of) {
  if (v.size() != n)
    throw std::invalid_argument(
        fmt::format("checkpoint: '{}' has {} values, '{}' has {}", name, v.size(), of, n));
}

void check_name(const std::string& name, const char* what) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    throw std::invalid_argument(
        fmt::format("checkpoint: {} name '{}' is empty, '.' or contains '/'", what, name));
}

void validate(const Checkpoint& c) {
  const std::size_t n = c.size(), m = c.contacts();
  for_each_checkpoint_field([&](auto f) {
    using F = decltype(f);
    check_length(F::of(c), F::name, n * std::size_t(F::components), "id");
  });
  for (const auto& [name, v] : c.particle_accumulators) {
    check_name(name, "accumulator");
    check_length(v, "accumulator " + name, n, "id");
  }
  check_length(c.contact_j, "contact_j", m, "contact_i");
  check_length(c.spring_x, "spring_x", m, "contact_i");
  check_length(c.spring_y, "spring_y", m, "contact_i");
  for (const auto& [name, v] : c.scalars) check_name(name, "scalar");
  for (const auto& [name, v] : c.spectrum) check_name(name, "spectrum state");
}

// The contents of a checkpoint read from `path` (the lengths were checked by the reads).
void check_contents(const std::string& path, const Checkpoint& c) {
  const FileCheck k(path);
  check_frame(k, c, particle_dataset);
  k.finite(particle_dataset("fx"), c.fx);
  k.finite(particle_dataset("fy"), c.fy);
  k.finite(particle_dataset("torque"), c.torque);
  for (const auto& [name, v] : c.particle_accumulators) k.finite("/accumulators/" + name, v);
  if (c.rng_state.size() != 4)
    k.fail("/rng_state", fmt::format("{} words (allowed: 4, the xoshiro256 state)", c.rng_state.size()));
  if (c.rng_state[0] == 0 && c.rng_state[1] == 0 && c.rng_state[2] == 0 && c.rng_state[3] == 0)
    k.fail("/rng_state", "all four words are 0 (not a generator state)");
  for (const char* name : kCheckpointScalars) {
    const auto it = c.scalars.find(name);
    if (it == c.scalars.end()) k.fail(std::string("/scalars@") + name, "missing (a checkpoint holds every scalar)");
    k.finite(std::string("/scalars@") + name, it->second);
  }
  k.in_range("/scalars@rebuilds", c.scalars.at("rebuilds"), 0, kMaxStep);
  for (const auto& [name, v] : c.spectrum) k.finite("/spectrum/" + name, v);
  // Contacts: ids are 0..N-1 (check_frame), so an id below N names an existing particle.
  const double n = double(c.size());
  std::vector<std::size_t> per(c.size(), 0);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pairs;
  pairs.reserve(c.contacts());
  for (std::size_t m = 0; m < c.contacts(); ++m) {
    const std::uint64_t i = c.contact_i[m], j = c.contact_j[m];
    if (double(i) >= n) k.fail_value("/contacts/i", m, double(i), fmt::format("an existing id, 0 to {}", c.size() - 1));
    if (double(j) >= n) k.fail_value("/contacts/j", m, double(j), fmt::format("an existing id, 0 to {}", c.size() - 1));
    if (i == j) k.fail(fmt::format("/contacts/i[{}]", m), fmt::format("particle {} in contact with itself", i));
    if (++per[i] > kMaxSpringsPerParticle)
      k.fail(fmt::format("/contacts/i[{}]", m),
             fmt::format("particle {} has more than {} springs (allowed: {})", i, kMaxSpringsPerParticle, kMaxSpringsPerParticle));
    pairs.emplace_back(i, j);
  }
  k.finite("/contacts/spring_x", c.spring_x);
  k.finite("/contacts/spring_y", c.spring_y);
  std::sort(pairs.begin(), pairs.end());
  const auto dup = std::adjacent_find(pairs.begin(), pairs.end());
  if (dup != pairs.end())
    k.fail("/contacts", fmt::format("the pair ({}, {}) appears twice (one spring per ordered pair)", dup->first, dup->second));
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  validate(c);
  write_hdf5_atomically(
      path,
      [&](H5File& f) {
        write_format_attrs(f, kCheckpointFormat, kCheckpointFormatVersion);
        write_frame(f, c, c.size());
        f.write_attr("/", "n_contacts", static_cast<std::int64_t>(c.contacts()));
        f.write_attr("/", deck::kResolvedDeckAttr, c.deck);
        f.write_1d("/rng_state", c.rng_state);
        for_each_checkpoint_field([&](auto fd) {
          using F = decltype(fd);
          if constexpr (F::components == 1)
            f.write_1d(particle_dataset(F::name), F::of(c));
          else
            f.write_2d(particle_dataset(F::name), F::of(c), c.size(), std::size_t(F::components));
        });
        f.create_group("/accumulators");
        for (const auto& [name, v] : c.particle_accumulators)
          f.write_1d("/accumulators/" + name, v);
        f.write_1d("/contacts/i", c.contact_i);
        f.write_1d("/contacts/j", c.contact_j);
        f.write_1d("/contacts/spring_x", c.spring_x);
        f.write_1d("/contacts/spring_y", c.spring_y);
        f.create_group("/scalars");
        for (const auto& [name, value] : c.scalars) f.write_attr("/scalars", name, value);
        if (!c.spectrum.empty()) {
          f.create_group("/spectrum");
          for (const auto& [name, v] : c.spectrum) f.write_1d("/spectrum/" + name, v);
        }
      },
      KeepPrevious::yes);
}

Checkpoint read_checkpoint_file(const std::string& path) {
  H5File f = H5File::open_read(path);
  Checkpoint c;
  c.format_version = check_format(f, kCheckpointFormat, kCheckpointFormatVersion);
  const std::size_t n = read_frame(f, c);
  c.deck = f.read_string_attr("/", deck::kResolvedDeckAttr);
  const auto m_attr = f.read_attr<std::int64_t>("/", "n_contacts");
  if (m_attr < 0) hdf5_fail(path, "/@n_contacts", fmt::format("negative ({})", m_attr));
  const auto m = static_cast<std::size_t>(m_attr);
  c.rng_state = f.read_1d<std::uint64_t>("/rng_state");
  for_each_checkpoint_field([&](auto fd) {
    using F = decltype(fd);
    using T = typename F::element;
    if constexpr (F::components == 1)
      F::of(c) = f.read_1d<T>(particle_dataset(F::name), n);
    else
      F::of(c) = f.read_2d<T>(particle_dataset(F::name), n, std::size_t(F::components));
  });
  for (const std::string& name : f.children("/accumulators"))
    c.particle_accumulators[name] = f.read_1d<double>("/accumulators/" + name, n);
  c.contact_i = f.read_1d<std::uint64_t>("/contacts/i", m);
  c.contact_j = f.read_1d<std::uint64_t>("/contacts/j", m);
  c.spring_x = f.read_1d<double>("/contacts/spring_x", m);
  c.spring_y = f.read_1d<double>("/contacts/spring_y", m);
  for (const std::string& name : f.attr_names("/scalars"))
    c.scalars[name] = f.read_attr<double>("/scalars", name);
  if (c.format_version >= 2 && f.exists("/spectrum"))
    for (const std::string& name : f.children("/spectrum"))
      c.spectrum[name] = f.read_1d<double>("/spectrum/" + name);
  check_contents(path, c);
  return c;
}

Checkpoint read_checkpoint(const std::string& path, std::string* used, const CheckpointCheck& accept) {
  const auto read = [&](const std::string& file) {
    if (used) *used = file;
    Checkpoint c = read_checkpoint_file(file);
    if (accept) accept(c, file);
    return c;
  };
  std::string main_error;
  try {
    return read(path);
  } catch (const FileError& e) {
    main_error = e.what();
  }
  const std::string prev = prev_path(path);
  std::fprintf(stderr, "sheardem: checkpoint unusable: %s\nsheardem: falling back to %s\n",
               main_error.c_str(), prev.c_str());
  try {
    return read(prev);
  } catch (const FileError& e) {
    throw FileError(
        fmt::format("no usable checkpoint: {}\n  and the previous one: {}", main_error, e.what()));
  }
}

}  // namespace sheardem::io
