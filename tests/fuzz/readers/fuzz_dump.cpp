// libFuzzer target for the LAMMPS dump parser spectrum::read_lammps_dump on raw bytes (written to a
// scratch file, since the parser reads a path). Its documented error for bad input is a
// std::runtime_error whose message starts with the file ("<file>:<line>: ..." or "<file>: ...");
// any other exception, or a message that does not name the file, is a finding (fuzz_common.hpp).
// Invariants of the returned frames: at least one; each with N >= 1 atoms and x, y, vx, vy of N
// values; L finite and > 0; the offset in [0, L); x, y in [0, L) (they are wrapped); vx, vy finite.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "invariants.hpp"
#include "spectrum/input.hpp"

namespace {
using namespace sheardem;
using namespace sheardem::fuzz;

void check_frames(const std::vector<spectrum::Frame>& frames, Invariants& inv) {
  if (frames.empty()) inv.length("frames", 0, 1);
  for (const spectrum::Frame& f : frames) {
    const std::size_t n = f.x.size();
    inv.at_least("atoms", double(n), 1);
    inv.length("y", f.y.size(), n);
    inv.length("vx", f.vx.size(), n);
    inv.length("vy", f.vy.size(), n);
    inv.positive("L", f.L);
    inv.at_least("offset", f.offset, 0);
    if (!(f.offset < f.L)) inv.at_least("offset: not below L", -1, 0);
    inv.finite("vx", f.vx);
    inv.finite("vy", f.vy);
    for (std::size_t k = 0; k < n; ++k) {
      inv.finite("x", f.x[k]);
      inv.finite("y", f.y[k]);
      inv.at_least("x (wrapped)", f.x[k], 0);
      inv.at_least("y (wrapped)", f.y[k], 0);
      if (!(f.x[k] < f.L) || !(f.y[k] < f.L)) inv.at_least("x or y (wrapped): not below L", -1, 0);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/input.dump";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  Invariants inv;
  try {
    check_frames(spectrum::read_lammps_dump(path), inv);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).rfind(path + ":", 0) != 0)
      finding("read_lammps_dump throws " + exception_type(e) + " without naming the file", e.what());
    return 0;
  } catch (const std::exception& e) {
    finding("read_lammps_dump throws " + exception_type(e), e.what());
    return 0;
  } catch (...) {
    finding("read_lammps_dump throws something that is not a std::exception", "");
    return 0;
  }
  if (const auto& b = inv.broken()) finding("read_lammps_dump returns invalid frames: " + b->kind, b->detail);
  return 0;
}
