// libFuzzer target for the checkpoint reader io::read_checkpoint_file on HDF5 files built from
// mutated datasets (h5_model.hpp). Contract and report mode: fuzz_common.hpp. Invariants of a
// returned checkpoint: step >= 0; time, strain, Lees-Edwards offset, every scalar, accumulator,
// spring and per-particle double finite; box length and diameters finite and > 0; ids unique and
// in 0 .. N-1; species 0 or 1; every contact names two existing, distinct ids.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "reader_fuzz.hpp"

namespace {
using namespace sheardem;
using namespace sheardem::fuzz;

io::Checkpoint valid_checkpoint(std::size_t n, bool spectrum) {
  io::Checkpoint c;
  c.step = 1000;
  c.time = 100.0;
  c.strain = 0.25;
  c.box_length = 10.0;
  c.le_offset = 2.5;
  c.rng_state = {0x9e3779b97f4a7c15ull, 0xbf58476d1ce4e5b9ull, 0x94d049bb133111ebull, 42};
  for (std::size_t k = 0; k < n; ++k) {
    c.id.push_back(n - 1 - k);  // the simulator's order is not the ids' order
    c.species.push_back(std::int32_t(k % 2));
    c.diameter.push_back(k % 2 ? 1.4 / 1.2 : 1.0 / 1.2);
    c.x.push_back(1.0 + 2.0 * double(k % 4));
    c.y.push_back(1.5 + 2.0 * double(k / 4));
    c.vx.push_back(0.01 * double(k));
    c.vy.push_back(-0.02 * double(k));
    c.omega.push_back(0.001 * double(k));
    c.fx.push_back(0.1);
    c.fy.push_back(-0.1);
    c.torque.push_back(0.0);
  }
  c.particle_accumulators["kinetic_xx"] = std::vector<double>(n, 0.5);
  c.particle_accumulators["z"] = std::vector<double>(n, 3.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {  // a chain of contacts between neighbours in the list
    c.contact_i.push_back(c.id[k]);
    c.contact_j.push_back(c.id[k + 1]);
    c.spring_x.push_back(1e-3 * double(k));
    c.spring_y.push_back(-1e-3);
  }
  // the simulator's scalars (stages/run.cpp writes these names)
  c.scalars = {{"shear_work", 1.5}, {"diss_normal", 0.75}, {"diss_tangential", 0.25}, {"diss_sliding", 0.125},
               {"kinetic0", 0.5},   {"elastic0", 0.01},    {"rebuilds", 12}};
  c.deck = "[system]\nn_particles = " + std::to_string(n) + "\n";
  if (spectrum) c.spectrum = {{"sum", {1.0, 2.0, 3.0}}, {"samples", {4.0}}};
  return c;
}

void read_and_check(const std::string& path, Invariants& inv) {
  const io::Checkpoint c = io::read_checkpoint_file(path);
  const std::size_t n = c.size();
  frame_invariants(c, inv);
  for (const auto& [name, v] : std::vector<std::pair<const char*, const std::vector<double>*>>{
           {"fx", &c.fx}, {"fy", &c.fy}, {"torque", &c.torque}}) {
    inv.length(name, v->size(), n);
    inv.finite(name, *v);
  }
  for (const auto& [name, v] : c.particle_accumulators) {
    inv.length("accumulator", v.size(), n);
    inv.finite("accumulator", v);
  }
  inv.length("contact_j", c.contact_j.size(), c.contacts());
  inv.length("spring_x", c.spring_x.size(), c.contacts());
  inv.length("spring_y", c.spring_y.size(), c.contacts());
  inv.contacts(c.id, c.contact_i, c.contact_j);
  inv.finite("spring_x", c.spring_x);
  inv.finite("spring_y", c.spring_y);
  for (const auto& [name, v] : c.scalars) inv.finite("scalar", v);
}

const std::vector<BaseFile>& bases() {  // N 4..8, each with and without a spectrum
  static const std::vector<BaseFile> b = make_bases(
      10,
      [](const std::string& path, std::size_t k) {
        io::write_checkpoint(path, valid_checkpoint(4 + k / 2, k % 2 == 1));
        return std::uint64_t(4 + k / 2);
      },
      read_and_check);
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return run_one("read_checkpoint_file", bases(), data, size, read_and_check);
}
