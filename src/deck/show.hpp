// A TOML node as the user wrote it, on one short line, for error messages (deck and sweep).
#pragma once
#include <toml++/toml.h>

#include <string>

namespace sheardem::deck {

std::string show_node(const toml::node& n);

}  // namespace sheardem::deck
