// What a restart may change: output keys, run.strain (extending or shortening a run), the run's
// backend, threads and progress printing. Every other key of [system], [contact], [shear] and
// run.dt changes the trajectory; trajectory_changes lists those whose values differ between the
// resolved deck a checkpoint holds and the deck of the restart (docs/deck.md "Restarts").
#pragma once
#include <string>
#include <vector>

namespace sheardem::deck {

struct KeyChange {
  std::string key;      // "contact.mu", "system.derived.box_length"
  std::string before;   // the checkpoint's value, as TOML ("(absent)" when it has none)
  std::string now;      // the restart deck's value
};

// Both arguments are resolved decks (resolved_toml). Keys the checkpoint's deck lacks (written by
// an older sheardem) are not changes; the caller may warn about them (`absent`).
std::vector<KeyChange> trajectory_changes(const std::string& checkpoint_deck, const std::string& restart_deck,
                                          std::vector<std::string>* absent = nullptr);

// `text` (a resolved deck) without its [<section>.derived] tables: those are checks of the rules of
// the sheardem that wrote it (a later one may derive another dt_max), not inputs. For comparing a
// folder's deck with a sweep point's by their inputs.
std::string without_derived_tables(const std::string& text, const std::string& source);

}  // namespace sheardem::deck
