// Helpers shared by the simulator tests: decks from a few lines of TOML, host copies of Views
// and of the whole System.
#pragma once
#include <Kokkos_Core.hpp>

#include <string>
#include <vector>

#include "deck/deck.hpp"

namespace sheardem::test {

// A deck from TOML text: the defaults of the paper plus what the test says.
inline Params deck(const std::string& toml) { return parse_deck(toml, "<test deck>"); }

template <class V>
std::vector<double> host_vector(const V& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  std::vector<double> out(h.extent(0));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = double(h(i));
  return out;
}

}  // namespace sheardem::test

#include "stages/simulation.hpp"

namespace sheardem::test {

// A host copy of every field of the simulation's System (a HostSystem; HostParticles is its old
// name). Fields index with [] and have size(); set_particles takes it back.
template <class Exec>
HostParticles host_particles(Simulation<Exec>& sim) {
  return host_copy(sim.system());
}

// Where each id sits in a host copy: h's index of id k at [k] (to compare runs in id order, so
// that reordering does not enter).
inline std::vector<std::size_t> id_order(const HostParticles& h) {
  std::vector<std::size_t> at(h.x.size());
  for (std::size_t i = 0; i < at.size(); ++i) at[std::size_t(h.id[i])] = i;
  return at;
}

// The energy budget after `steps` steps from the start of shear, an output row at the last:
// residual = work - change of kinetic and elastic energy - dissipation (normal, tangential).
struct Budget {
  double work = 0, diss_normal = 0, diss_tangential = 0, residual = 0;
};
template <class Exec>
Budget sheared_budget(Simulation<Exec>& sim, int steps) {
  for (int s = 0; s < steps; ++s) sim.step(s == steps - 1);
  const Totals t = sim.record();
  const auto& e = sim.energy();
  const double kinetic = Simulation<Exec>::kinetic_energy(t), elastic = t.elastic_n + t.elastic_t;
  return {e.work, e.diss_normal, e.diss_tangential,
          e.work - (kinetic - e.kinetic0) - (elastic - e.elastic0) - e.diss_normal - e.diss_tangential};
}

// Run `steps` steps, averaging `record()` every `every` steps over the last `average` steps.
struct Averages {
  double spin = 0, shear_stress = 0, pressure = 0, temperature = 0;
  int samples = 0;
};

template <class Exec>
Averages run_and_average(Simulation<Exec>& sim, int steps, int average, int every = 50) {
  Averages a;
  const double area = sim.box().L * sim.box().L, n = sim.system().n;
  for (int s = 1; s <= steps; ++s) {
    const bool sample = s > steps - average && s % every == 0;
    sim.step(sample);
    if (!sample) continue;
    const Totals t = sim.record();
    a.spin += t.spin / n;
    a.shear_stress += -(t.mcxy + 0.5 * (t.pxy + t.pyx)) / area;
    a.pressure += 0.5 * (t.mcxx + t.mcyy + t.pxx + t.pyy) / area;
    a.temperature += 0.5 * (t.mcxx + t.mcyy) / n;
    ++a.samples;
  }
  a.spin /= a.samples;
  a.shear_stress /= a.samples;
  a.pressure /= a.samples;
  a.temperature /= a.samples;
  return a;
}

}  // namespace sheardem::test
