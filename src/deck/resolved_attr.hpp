// The name of the HDF5 root attribute that holds a run's resolved deck (resolved_toml) in every
// file sheardem writes: timeseries.h5, snapshots, checkpoint.h5, theory.h5 (docs/output-format.md).
// No includes, so src/io uses it without depending on the deck parser.
#pragma once

namespace sheardem::deck {

inline constexpr const char* kResolvedDeckAttr = "deck";
// theory.h5 files written before the name was one hold it as "resolved_deck" (format_version 1
// unchanged): a reader of theory.h5 should accept that name too. No C++ code reads it back;
// tools/plot/sheardem_plot/h5io.py (Theory) does. spectrum.h5 keeps its own `source` attribute
// (the deck, or the command line of `sheardem spectrum`), which is written by src/spectrum/.
inline constexpr const char* kResolvedDeckAttrBefore = "resolved_deck";

}  // namespace sheardem::deck
