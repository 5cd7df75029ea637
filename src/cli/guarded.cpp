#include "cli/guarded.hpp"

#include <cstdio>
#include <exception>

#include "deck/deck.hpp"
#include "io/file_check.hpp"
#include "stages/simulation.hpp"

namespace sheardem::cli {

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const DeckError& e) {
    std::fprintf(stderr, "sheardem: %s\n", e.what());
    return 2;
  } catch (const io::FileError& e) {  // a file we read back that is not what it must be
    std::fprintf(stderr, "sheardem: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sheardem: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace sheardem::cli
