// libFuzzer target for the snapshot reader io::read_snapshot on HDF5 files built from mutated
// datasets (h5_model.hpp). Contract and report mode: fuzz_common.hpp. Invariants of a returned
// snapshot: step >= 0; time, strain, Lees-Edwards offset and every per-particle double finite; box
// length and diameters finite and > 0; ids unique and in 0 .. N-1; species 0 or 1.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "reader_fuzz.hpp"

namespace {
using namespace sheardem;
using namespace sheardem::fuzz;

io::Snapshot valid_snapshot(std::size_t n) {
  io::Snapshot s;
  s.step = 2000;
  s.time = 200.0;
  s.strain = 0.5;
  s.box_length = 10.0;
  s.le_offset = 5.0;
  for (std::size_t k = 0; k < n; ++k) {
    s.id.push_back((k + 3) % n);
    s.species.push_back(std::int32_t(k % 2));
    s.diameter.push_back(k % 2 ? 1.4 / 1.2 : 1.0 / 1.2);
    s.x.push_back(1.0 + 2.0 * double(k % 4));
    s.y.push_back(1.5 + 2.0 * double(k / 4));
    s.vx.push_back(0.01 * double(k));
    s.vy.push_back(-0.02 * double(k));
    s.omega.push_back(0.001 * double(k));
  }
  s.deck = "[system]\nn_particles = " + std::to_string(n) + "\n";
  return s;
}

void read_and_check(const std::string& path, Invariants& inv) {
  const io::Snapshot s = io::read_snapshot(path);
  const std::size_t n = s.size();
  inv.at_least("step", double(s.step), 0);
  inv.finite("time", s.time);
  inv.finite("strain", s.strain);
  inv.finite("lees_edwards_offset", s.le_offset);
  inv.positive("box_length", s.box_length);
  inv.length("species", s.species.size(), n);
  for (const auto& [name, v] : std::vector<std::pair<const char*, const std::vector<double>*>>{
           {"diameter", &s.diameter}, {"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy},
           {"omega", &s.omega}}) {
    inv.length(name, v->size(), n);
    inv.finite(name, *v);
  }
  inv.positive("diameter", s.diameter);
  inv.ids("id", s.id);
  inv.species("species", s.species);
}

const std::vector<BaseFile>& bases() {
  static const std::vector<BaseFile> b = [] {
    std::vector<BaseFile> out;
    for (std::size_t n = 4; n <= 8; ++n) {
      const std::string path = scratch_dir() + "/valid.h5";
      io::write_snapshot(path, valid_snapshot(n));
      out.push_back({load_model(path), n});
    }
    check_bases(out, read_and_check);
    return out;
  }();
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return run_one("read_snapshot", bases(), data, size, read_and_check);
}
