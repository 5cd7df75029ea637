// The LAMMPS peer input written from a deck carries the deck's scene: the same stiffnesses, the
// dashpots translated to LAMMPS's gamma = eta / m_eff (m_eff = m/2 for equal unit masses), the
// diameters, box, time step, rate, skin, and the warm/timed run lengths.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "deck/deck.hpp"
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

}  // namespace
