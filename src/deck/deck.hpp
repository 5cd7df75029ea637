// Input decks (TOML): schema, validation with messages that name file, key, value and allowed
// range, the resolved deck written next to every run's output.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "deck/params.hpp"
#include "physics/spring_dashpot.hpp"

namespace sheardem {

// Any problem with a deck. what() is the full one-line (or few-line) message for the user:
// "<file>: [section] key = value: <problem>; allowed: <range>". The CLI prints it and exits 2.
class DeckError : public std::runtime_error {
 public:
  DeckError(std::string message, std::string key)
      : std::runtime_error(std::move(message)), key_(std::move(key)) {}
  const std::string& key() const { return key_; }  // "section.key" ("" when not one key)
 private:
  std::string key_;
};

// Parse TOML text (from `source`, used in messages) plus overrides "section.key=value"
// (TOML value syntax; bare words are taken as strings), validate, derive. Throws DeckError.
Params parse_deck(const std::string& toml_text, const std::string& source,
                  const std::vector<std::string>& overrides = {});
Params load_deck(const std::string& path, const std::vector<std::string>& overrides = {});

// The fully resolved deck as TOML: every key with its value, derived values in [derived]
// tables per section, comments with units. parse_deck(resolved_toml(p)) gives back p.
std::string resolved_toml(const Params& p);

// The largest dt the deck accepts for this contact (src/physics/spring_dashpot.hpp, which also
// has stiffness_from_restitution and restitution_from_stiffness).
inline double stability_dt(const ContactParams& c) {
  return stability_dt(c.k_n, c.eta_n, c.k_t, c.eta_t, c.mu, c.rotation);
}

}  // namespace sheardem
