// The one place that maps failures to exit statuses: 0 ok, 2 bad input (DeckError), 3 the
// simulation stopped (SimulationError), 1 anything else; the message goes to stderr.
#pragma once
#include <functional>

namespace sheardem::cli {

int guarded(const std::function<int()>& body);

}  // namespace sheardem::cli
