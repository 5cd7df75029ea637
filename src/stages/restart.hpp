// Between a Simulation and the host-side file structs: snapshots, checkpoints, restart.
#pragma once
#include <map>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "deck/compare.hpp"
#include "deck/deck.hpp"
#include "io/checkpoint.hpp"
#include "io/file_check.hpp"
#include "io/snapshot.hpp"
#include "stages/simulation.hpp"

namespace sheardem {

template <class V>
auto host_copy(const V& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

// A field's View -> the file struct's vector (row-major, n x components), and back.
template <class V, class T>
void to_vector(const V& v, std::vector<T>& out) {
  auto h = host_copy(v);
  if constexpr (V::rank == 1) {
    out.resize(h.extent(0));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = T(h(i));
  } else {
    const std::size_t cols = h.extent(1);
    out.resize(h.extent(0) * cols);
    for (std::size_t i = 0; i < h.extent(0); ++i)
      for (std::size_t k = 0; k < cols; ++k) out[i * cols + k] = T(h(i, k));
  }
}

template <class T, class V>
void from_vector(const std::vector<T>& in, const V& v) {  // v: a host View of the right size
  if constexpr (V::rank == 1) {
    for (std::size_t i = 0; i < v.extent(0); ++i) v(i) = in[i];
  } else {
    const std::size_t cols = v.extent(1);
    for (std::size_t i = 0; i < v.extent(0); ++i)
      for (std::size_t k = 0; k < cols; ++k) v(i, k) = in[i * cols + k];
  }
}

// The clock and the box of the simulation's current state: the header of both files.
template <class ExecSpace>
io::Frame frame_of(Simulation<ExecSpace>& sim) {
  io::Frame h;
  h.step = sim.step_count();
  h.time = sim.time();
  h.strain = sim.strain();
  h.le_offset = sim.box().offset;
  h.box_length = sim.box().L;
  return h;
}

template <class ExecSpace>
io::Snapshot make_snapshot(Simulation<ExecSpace>& sim, const std::string& deck) {
  const auto& s = sim.system();
  io::Snapshot snap;
  static_cast<io::Frame&>(snap) = frame_of(sim);
  for_each_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::snapshot) to_vector(F::of(s), F::of(snap));
  });
  snap.deck = deck;
  return snap;
}

template <class ExecSpace>
io::Checkpoint make_checkpoint(Simulation<ExecSpace>& sim, const std::string& deck) {
  auto& s = sim.system();
  io::Checkpoint c;
  static_cast<io::Frame&>(c) = frame_of(sim);
  for_each_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::checkpointed) to_vector(F::of(s), F::of(c));
  });
  // springs of the current list, keyed by global ids
  auto& list = sim.neighbors();
  const auto springs = list.springs.rows();
  auto cnt = host_copy(list.count);
  auto nb = host_copy(list.neighbors);
  auto lx = host_copy(springs.x);
  auto ly = host_copy(springs.y);
  for (int i = 0; i < s.n; ++i) {
    for (int k = 0; k < cnt(i); ++k) {
      if (lx(i, k) == 0.0 && ly(i, k) == 0.0) continue;
      c.contact_i.push_back(c.id[i]);
      c.contact_j.push_back(c.id[nb(i, k)]);
      c.spring_x.push_back(lx(i, k));
      c.spring_y.push_back(ly(i, k));
    }
  }
  const auto& e = sim.energy();
  c.scalars = {{"shear_work", e.work},         {"diss_normal", e.diss_normal},
               {"diss_tangential", e.diss_tangential}, {"diss_sliding", e.diss_sliding},
               {"kinetic0", e.kinetic0},       {"elastic0", e.elastic0},
               {"rebuilds", double(sim.rebuilds())}};
  c.rng_state.assign(sim.rng().state().begin(), sim.rng().state().end());
  c.deck = deck;
  return c;
}

// A restart continues the run that wrote the checkpoint `c` (read from `file`) under the deck
// `p` (resolved text `deck`): the same physics (DeckError naming each changed key with both
// values, exit 2), and a checkpoint whose N, L and clock that physics can have produced
// (FileError: the next file is tried). run.strain may change (extending a run); when the
// checkpoint is already past it, DeckError names run.strain.
inline void check_restart(const Params& p, const std::string& deck, const io::Checkpoint& c, const std::string& file) {
  std::vector<std::string> absent;
  const auto changes = deck::trajectory_changes(c.deck, deck, &absent);
  if (!changes.empty()) {
    std::string list;
    for (const auto& ch : changes) list += fmt::format("\n  {}: {} in the checkpoint, {} in this deck", ch.key, ch.before, ch.now);
    throw DeckError(fmt::format("{}: --restart: this deck changes the physics of the run that wrote {}:{}\n"
                                "  a restart continues the same trajectory; only [output], run.strain (or run.steps), "
                                "run.backend, run.skin, run.reorder_every, run.progress_seconds and the threads may "
                                "change (docs/deck.md \"Restarts\"). Put the values back, or start a new run in "
                                "another --out",
                                p.source, file, list),
                    changes.front().key);
  }
  for (const auto& key : absent)
    std::fprintf(stderr, "sheardem: warning: %s: its deck has no %s (an older sheardem): not compared\n",
                 file.c_str(), key.c_str());
  const io::FileCheck k(file);
  if (std::int64_t(c.size()) != p.system.n_particles)
    k.fail("/@n_particles", fmt::format("{} particles; its own deck says system.n_particles = {}", c.size(),
                                        p.system.n_particles));
  if (std::abs(c.box_length - p.system.box_length) > 1e-12 * p.system.box_length)
    k.fail_value("/@box_length", c.box_length, fmt::format("L = {} of its deck", p.system.box_length));
  const RunSettings run = RunSettings::from(p);
  const double strain = run.strain_at(c.step), time = double(c.step) * p.run.dt;
  if (std::abs(c.strain - strain) > 1e-9 * std::max(1.0, std::abs(strain)))
    k.fail_value("/@strain", c.strain, fmt::format("step {} x dt x rate = {} of its deck", c.step, strain));
  if (std::abs(c.time - time) > 1e-9 * std::max(1.0, time))
    k.fail_value("/@time", c.time, fmt::format("step {} x dt = {} of its deck", c.step, time));
  if (c.step > p.run.steps)
    throw DeckError(fmt::format("{}: --restart: {} is at step {} (strain {:.6g}), past run.strain = {} (step {}): "
                                "nothing is left to run; raise run.strain to extend the run",
                                p.source, file, c.step, c.strain, p.run.strain, p.run.steps),
                    "run.strain");
}

template <class ExecSpace>
void restore_checkpoint(Simulation<ExecSpace>& sim, const io::Checkpoint& c) {
  const auto& p = sim.params();
  if (std::int64_t(c.size()) != p.system.n_particles || std::abs(c.box_length - p.system.box_length) > 1e-12 * c.box_length)
    throw std::logic_error("restore_checkpoint: N or L differ from the deck (check_restart first)");
  HostSystem h{int(c.size())};
  for_each_field([&](auto f) {
    using F = decltype(f);
    if constexpr (F::checkpointed) from_vector(F::of(c), F::of(h));
  });
  sim.box().offset = c.le_offset;
  // keeps this order (the list is built at the first step); forces F(t) too: the first half
  // kick needs them
  sim.set_particles(h, Simulation<ExecSpace>::Fields::checkpointed);
  auto& s = sim.system();
  // springs into history rows, keyed by partner id, in the checkpoint's particle order
  std::unordered_map<std::uint64_t, int> local;
  for (std::size_t i = 0; i < c.id.size(); ++i) local[c.id[i]] = int(i);
  std::vector<int> per(c.id.size(), 0);
  int most = 0;
  for (auto gi : c.contact_i) most = std::max(most, ++per[local.at(gi)]);
  auto& hist = sim.history();
  hist.capacity = std::max(most + 4, 8);
  hist.allocate(s.n);
  auto hc = Kokkos::create_mirror_view(hist.count);
  auto hp = Kokkos::create_mirror_view(hist.partner);
  auto hx = Kokkos::create_mirror_view(hist.sx);
  auto hy = Kokkos::create_mirror_view(hist.sy);
  Kokkos::deep_copy(hc, 0);
  for (std::size_t k = 0; k < c.contact_i.size(); ++k) {
    const int i = local.at(c.contact_i[k]);
    const int slot = hc(i)++;
    hp(i, slot) = c.contact_j[k];
    hx(i, slot) = c.spring_x[k];
    hy(i, slot) = c.spring_y[k];
  }
  Kokkos::deep_copy(hist.count, hc);
  Kokkos::deep_copy(hist.partner, hp);
  Kokkos::deep_copy(hist.sx, hx);
  Kokkos::deep_copy(hist.sy, hy);
  auto& e = sim.energy();
  e.work = c.scalars.at("shear_work");
  e.diss_normal = c.scalars.at("diss_normal");
  e.diss_tangential = c.scalars.at("diss_tangential");
  e.diss_sliding = c.scalars.at("diss_sliding");
  e.kinetic0 = c.scalars.at("kinetic0");
  e.elastic0 = c.scalars.at("elastic0");
  if (c.rng_state.size() == 4) sim.rng().set_state({c.rng_state[0], c.rng_state[1], c.rng_state[2], c.rng_state[3]});
  sim.set_clock(c.step, std::int64_t(c.scalars.at("rebuilds")));
  sim.mark_history_loaded();
}

}  // namespace sheardem
