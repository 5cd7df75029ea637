// libFuzzer target for the deck parser. Any input must either parse or throw DeckError; a
// deck that parses must survive the resolved-deck round trip unchanged. Leading lines
// "#set section.key=value" are passed as --set overrides, so overrides get fuzzed too.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "deck/deck.hpp"

namespace {

std::vector<std::string> leading_overrides(const std::string& text) {
  std::vector<std::string> overrides;
  std::size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0) {
    const std::size_t end = text.find('\n', pos);
    overrides.push_back(text.substr(pos + 5, end == std::string::npos ? end : end - pos - 5));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return overrides;
}

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_deck: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sheardem::Params p;
  try {
    p = sheardem::parse_deck(text, "fuzz.toml", leading_overrides(text));
  } catch (const sheardem::DeckError&) {
    return 0;  // a rejected deck is fine; anything else escaping is a crash
  }
  const std::string resolved = sheardem::resolved_toml(p);
  try {
    const sheardem::Params q = sheardem::parse_deck(resolved, "fuzz.toml");
    if (sheardem::resolved_toml(q) != resolved) fail("round trip changed the deck", resolved);
  } catch (const sheardem::DeckError& e) {
    fail(e.what(), resolved);
  }
  return 0;
}
