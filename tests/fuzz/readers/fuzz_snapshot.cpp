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
  frame_invariants(io::read_snapshot(path), inv);
}

const std::vector<BaseFile>& bases() {  // N 4..8
  static const std::vector<BaseFile> b = make_bases(
      5,
      [](const std::string& path, std::size_t k) {
        io::write_snapshot(path, valid_snapshot(4 + k));
        return std::uint64_t(4 + k);
      },
      read_and_check);
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return run_one("read_snapshot", bases(), data, size, read_and_check);
}
