// Names of the state's entries (private to the library): what a message or a table calls a
// coordinate, from the one layout (layOutState; docs/theory.md 1).
#pragma once

#include <string>

#include "tethys/model.hpp"

namespace tethys::detail {

/// A tether's modal coordinate i (ModalIntegrals order): "long1", "inplane2", "outplane1", ...
std::string modalName(const ModalIntegrals& mi, int i);

/// State entry i: "<link>.<coordinate>" ("tape.pitch_rate", "tape.inplane1", "station.quat_w",
/// "tape.reel_length", ...), or the block it belongs to ("reference orbit", "pinned orbit").
std::string stateEntryName(const Model& model, int i);
/// The link whose slices hold state entry i, or -1 (the reference or pinned orbit's blocks).
int stateEntryLink(const Model& model, int i);

}  // namespace tethys::detail
