// The body of an HDF5 reader fuzzer: valid base files (made once by the project's writer and
// loaded as models), a mutated copy written per input, the reader called on it, and the contract
// of fuzz_common.hpp enforced on the outcome.
#pragma once
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "h5_model.hpp"
#include "invariants.hpp"
#include "io/file_check.hpp"

namespace sheardem::fuzz {

// "<type>: <message>" with the scratch directory taken out, so one cause is one kind.
inline std::string exception_kind(const char* reader, const std::exception& e) {
  std::string what = e.what();
  for (std::size_t at; (at = what.find(scratch_dir())) != std::string::npos;)
    what.replace(at, scratch_dir().size(), "<dir>");
  if (what.size() > 100) what = what.substr(0, 100) + "...";
  return std::string(reader) + " throws " + exception_type(e) + ": " + what;
}

struct BaseFile {
  Model model;
  std::uint64_t n = 0;  // particles
};

// Runs one input. `bases` are the valid files' models; `read_and_check(path, inv)` calls the
// reader and fills `inv` with what the returned object breaks.
template <class ReadAndCheck>
int run_one(const char* reader, const std::vector<BaseFile>& bases, const std::uint8_t* data,
            std::size_t size, ReadAndCheck&& read_and_check) {
  FuzzedDataProvider in(data, size);
  const BaseFile& base = bases[in.ConsumeIntegralInRange<std::size_t>(0, bases.size() - 1)];
  Model m = base.model;
  mutate(m, in, base.n);
  const std::string path = scratch_dir() + "/input.h5";
  try {
    write_model(path, m);
  } catch (const std::exception&) {
    return -1;  // a recipe the writer cannot spell (an attribute on a dropped object): not kept
  }
  Invariants inv;
  try {
    read_and_check(path, inv);
  } catch (const io::FileError&) {
    return 0;  // refused, as it should be
  } catch (const std::exception& e) {
    finding(exception_kind(reader, e), e.what());
    return 0;
  } catch (...) {
    finding(std::string(reader) + " throws something that is not a std::exception", "");
    return 0;
  }
  if (const auto& b = inv.broken())
    finding(std::string(reader) + " returns an invalid object: " + b->kind, b->detail);
  return 0;
}

// The unmutated base files must read back and keep every invariant, or the fuzzer tests nothing.
template <class ReadAndCheck>
void check_bases(const std::vector<BaseFile>& bases, ReadAndCheck&& read_and_check) {
  for (const BaseFile& b : bases) {
    const std::string path = scratch_dir() + "/base.h5";
    write_model(path, b.model);
    Invariants inv;
    try {
      read_and_check(path, inv);
    } catch (const std::exception& e) {
      harness_error(std::string("a valid base file is refused: ") + e.what());
    }
    if (inv.broken()) harness_error("a valid base file breaks an invariant: " + inv.broken()->detail);
  }
}

// The valid base files: `write(path, k)` writes the k-th (k < count) with the project's writer and
// returns its N; each is loaded as a model and checked (check_bases) once.
template <class Write, class ReadAndCheck>
std::vector<BaseFile> make_bases(std::size_t count, Write&& write, ReadAndCheck&& read_and_check) {
  std::vector<BaseFile> out;
  for (std::size_t k = 0; k < count; ++k) {
    const std::string path = scratch_dir() + "/valid.h5";
    const std::uint64_t n = write(path, k);
    out.push_back({load_model(path), n});
  }
  check_bases(out, read_and_check);
  return out;
}

// The invariants a returned snapshot and checkpoint share: the frame header and the particle state.
template <class Frame>
void frame_invariants(const Frame& s, Invariants& inv) {
  const std::size_t n = s.size();
  inv.at_least("step", double(s.step), 0);
  inv.finite("time", s.time);
  inv.finite("strain", s.strain);
  inv.finite("lees_edwards_offset", s.le_offset);
  inv.positive("box_length", s.box_length);
  inv.length("species", s.species.size(), n);
  for (const auto& [name, v] : std::vector<std::pair<const char*, const std::vector<double>*>>{
           {"diameter", &s.diameter}, {"x", &s.x}, {"y", &s.y}, {"vx", &s.vx}, {"vy", &s.vy}, {"omega", &s.omega}}) {
    inv.length(name, v->size(), n);
    inv.finite(name, *v);
  }
  inv.positive("diameter", s.diameter);
  inv.ids("id", s.id);
  inv.species("species", s.species);
}

}  // namespace sheardem::fuzz
