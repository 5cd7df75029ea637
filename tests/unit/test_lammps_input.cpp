// The LAMMPS peer input written from a deck carries the deck's scene: the same stiffnesses, the
// dashpots translated to LAMMPS's gamma = eta / m_eff (m_eff = m/2 for equal unit masses), the
// diameters, box, time step, rate, skin, and the warm/timed run lengths. And the other way, a
// LAMMPS dump read back: a declared atom count the file cannot hold is refused before anything is
// allocated (issue 26, item 5).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deck/deck.hpp"
#include "spectrum/input.hpp"
#include "stages/lammps_input.hpp"

namespace {
using namespace sheardem;

std::vector<std::string> words_after(const std::string& text, const std::string& head) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(head, 0) == 0) {
      std::istringstream w(line.substr(head.size()));
      std::vector<std::string> out;
      for (std::string s; w >> s;) out.push_back(s);
      return out;
    }
  }
  return {};
}

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(LammpsInput, CarriesTheDecksScene) {
  const Params p = parse_deck(
      "[system]\nn_particles = 512\nphi = 0.82\nseed = 7\n[contact]\ne_n = 0.5\nmu = 0.4\n"
      "[shear]\nrate = 1e-3\n[run]\ndt = 0.05\nstrain = 1.0\nskin = 0.2\n",
      "deck.toml");
  LammpsRun r;
  r.warm_steps = 123;
  r.measured_steps = 456;
  const std::string in = lammps_input(p, r);
  const auto gran = words_after(in, "pair_style      gran/hooke/history");
  ASSERT_EQ(gran.size(), 6u) << in;
  EXPECT_DOUBLE_EQ(num(gran[0]), p.contact.k_n);
  EXPECT_DOUBLE_EQ(num(gran[1]), p.contact.k_t);
  EXPECT_DOUBLE_EQ(num(gran[2]), 2.0 * p.contact.eta_n);  // gamma_n = eta_n / m_eff
  EXPECT_DOUBLE_EQ(num(gran[3]), 2.0 * p.contact.eta_t);
  EXPECT_DOUBLE_EQ(num(gran[4]), 0.4);
  const auto box = words_after(in, "region          box prism");
  ASSERT_GE(box.size(), 4u);
  EXPECT_DOUBLE_EQ(num(box[1]), p.system.box_length);
  EXPECT_DOUBLE_EQ(num(words_after(in, "set             type 1 diameter").at(0)), p.system.d_small);
  EXPECT_DOUBLE_EQ(num(words_after(in, "set             type 2 diameter").at(0)), p.system.d_large);
  EXPECT_EQ(words_after(in, "create_atoms    1 random").at(0), "256");
  EXPECT_EQ(words_after(in, "create_atoms    2 random").at(0), "256");
  EXPECT_DOUBLE_EQ(num(words_after(in, "timestep").at(0)), 0.05);
  EXPECT_DOUBLE_EQ(num(words_after(in, "neighbor").at(0)), 0.2);
  const auto deform = words_after(in, "fix             shear all deform 1 xy erate");
  ASSERT_FALSE(deform.empty());
  EXPECT_DOUBLE_EQ(num(deform[0]), 1e-3);
  EXPECT_NE(in.find("run             123\n"), std::string::npos);
  EXPECT_NE(in.find("run             456\n"), std::string::npos);
  EXPECT_NE(in.find("fix             integ all nve/sphere disc"), std::string::npos);
}

// Caps the address space at what the process has mapped now plus `extra` bytes while it lives, so
// a reader that allocates a declared size before checking it fails at once (std::bad_alloc)
// instead of swapping or meeting the OOM killer.
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(unsigned long long extra) {
    if (getrlimit(RLIMIT_AS, &old_) != 0) return;
    unsigned long long pages = 0;
    if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
      std::fclose(f);
    }
    if (pages == 0) return;
    rlimit cap = old_;
    cap.rlim_cur = pages * static_cast<unsigned long long>(sysconf(_SC_PAGESIZE)) + extra;
    if (old_.rlim_max != RLIM_INFINITY && cap.rlim_cur > old_.rlim_max) cap.rlim_cur = old_.rlim_max;
    active_ = setrlimit(RLIMIT_AS, &cap) == 0;
  }
  ~AddressSpaceCap() {
    if (active_) setrlimit(RLIMIT_AS, &old_);
  }
  AddressSpaceCap(const AddressSpaceCap&) = delete;
  AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;

 private:
  rlimit old_{};
  bool active_ = false;
};

// Issue 26, item 5: a 217-byte dump declaring 1999999999 atoms made the reader resize 4 arrays of
// 2e9 doubles (64 GB) before reading an atom line. The count must be refused first, with the file,
// the line of the count, the value and the allowed range (its 78 bytes of atom lines hold at most 6
// lines of 6 columns).
TEST(LammpsDump, RefusesAnAtomCountTheFileCannotHold) {
  const std::string dump =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1999999999\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
      "0 10 0\n0 10 0\n-0.5 0.5 0\nITEM: ATOMS id type x y vx vy\n1 1 0.5 0.5 0.01 0\n"
      "2 2 5.25 5.0 0 0.02\n3 1 9.5 9.5 -0.01 0\n4 2 2.5 7.5 0 0.3\n";
  ASSERT_EQ(dump.size(), 217u);
  const std::string path = "test_lammps_input_absurd.dump";
  {
    std::ofstream out(path, std::ios::binary);
    out << dump;
  }
  std::string message;
  {
    AddressSpaceCap cap(1ull << 30);  // 1 GiB more than now: the old reader's 64 GB fails here
    try {
      spectrum::read_lammps_dump(path);
      message = "(returned)";
    } catch (const std::bad_alloc&) {
      message = "(std::bad_alloc: the declared count was allocated before it was checked)";
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  }
  std::remove(path.c_str());
  EXPECT_NE(message.find(path + ":4:"), std::string::npos) << message;  // the count's line
  EXPECT_NE(message.find("1999999999"), std::string::npos) << message;
  EXPECT_NE(message.find("allowed: 1 to 6)"), std::string::npos) << message;
}

// The count must also fit what the file holds in a longer dump: one atom line short is an error at
// the count's line too, and the exact count still reads.
TEST(LammpsDump, AtomCountBoundIsExact) {
  const std::string head =
      "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n";
  const std::string rest =
      "\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 1\nITEM: ATOMS x y vx vy\n1 1 0 0\n2 2 0 0\n3 3 0 0";
  const std::string path = "test_lammps_input_exact.dump";
  auto write = [&](const char* n) {
    std::ofstream out(path, std::ios::binary);
    out << head << n << rest;
  };
  write("3");
  const auto frames = spectrum::read_lammps_dump(path);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].size(), 3);
  EXPECT_EQ(frames[0].step, 7);
  write("4");
  try {
    spectrum::read_lammps_dump(path);
    ADD_FAILURE() << "a count of 4 with 3 atom lines was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed: 1 to 3)"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
