// The k_max -> grid rule lives in core/spectrum_grid.hpp (the deck needs it too); this name stays
// for src/cli/spectrum_command.cpp until it includes that header itself.
#pragma once
#include "core/spectrum_grid.hpp"
