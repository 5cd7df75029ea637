// What a restart and a sweep compare between two resolved decks (src/deck/compare.hpp): the
// trajectory keys by value, input keys before derived ones; the derived tables are checks of the
// sheardem that wrote a deck, so a folder written before the dt_max of 2026-12-22 is still the
// same run by its inputs.
#include <gtest/gtest.h>

#include <string>

#include "deck/compare.hpp"
#include "deck/deck.hpp"
#include "support/fixtures.hpp"

namespace {
using namespace sheardem;

std::string resolved(const std::string& extra, const std::string& phi = "0.84") {
  return resolved_toml(
      test::deck("[system]\nn_particles = 64\nphi = " + phi + "\n[run]\ndt = 0.02\nsteps = 10\n" + extra));
}

TEST(DeckCompare, TrajectoryKeysDifferByValueInputKeysFirst) {
  const std::string a = resolved(""), b = resolved("[contact]\nmu = 0.3\n");
  EXPECT_TRUE(deck::trajectory_changes(a, a).empty());
  const auto c = deck::trajectory_changes(a, b);
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.front().key, "contact.mu");
  EXPECT_EQ(c.front().before, "0.5");
  EXPECT_EQ(c.front().now, "0.3");
  // output keys and run.steps are not trajectory keys
  EXPECT_TRUE(deck::trajectory_changes(a, resolved("[output]\ntimeseries_every = 7\n")).empty());
  // an input key is named before the derived values it moves
  const auto phi = deck::trajectory_changes(a, resolved("", "0.8"));
  ASSERT_GE(phi.size(), 2u);
  EXPECT_EQ(phi.front().key, "system.phi");
  EXPECT_EQ(phi.back().key, "system.derived.box_length");
}

TEST(DeckCompare, ADerivedValueOfAnotherVersionDoesNotMakeAnotherRun) {
  std::string old = resolved("");
  const auto at = old.find("dt_max = ");
  ASSERT_NE(at, std::string::npos);
  old.replace(at, old.find(' ', at + 9) - at, "dt_max = 1.8669528273328073");  // the bound before 2026-12-22
  EXPECT_THROW(parse_deck(old, "<old folder>"), DeckError);  // as a deck it fails its own checks
  const Params p = parse_deck(deck::without_derived_tables(old, "<old folder>"), "<old folder>");
  EXPECT_EQ(resolved_toml(p).substr(resolved_toml(p).find("[system]")),
            resolved("").substr(resolved("").find("[system]")));
}

}  // namespace
