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
