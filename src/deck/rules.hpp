// Inside the deck parser: the rules between keys that a key table cannot state (contradictions,
// pairs that go together, values derived from other sections), run after each section's table
// has been read. The physics of the derivations is in src/physics/.
#pragma once
#include <toml++/toml.h>

#include "deck/params.hpp"
#include "deck/section.hpp"

namespace sheardem::deck {

void system_rules(const Section& s, Params& p);
void contact_rules(const Section& s, Params& p);
void run_rules(const Section& s, const Section& shear, Params& p);
void output_rules(const Section& s, Params& p);
void spectrum_rules(const Section& s, Params& p);
void theory_rules(const Section& s, Params& p);

// [section.derived] tables (written by resolved_toml) are checks, not inputs: each value given
// must equal the one derived from the inputs (relative kDerivedTolerance).
void check_derived_tables(const Context& ctx, const toml::table& root, const Params& p);

inline constexpr double kDerivedTolerance = 1e-12;

}  // namespace sheardem::deck
