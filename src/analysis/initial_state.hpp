// The steps of the initial state (private to the library; docs/theory.md 6).
#pragma once

#include <vector>

#include "tethys/model.hpp"

namespace tethys::detail {

/// A free first link: its Encke state placed so that the system's centre of mass is on the
/// reference orbit at t = 0 (nothing for a pinned one).
void placeFirstLink(const Model& model, VecX& y);

/// The longitudinal modal coordinates at the state indices eq_index such that their equations
/// balance with every other coordinate held in its present motion (all free accelerations
/// zero; a free chain held relative to its centre of mass). Throws SpecError, at the first
/// tether that asked for it, if Newton does not converge.
void solveLongitudinalEquilibrium(const Model& model, const std::vector<int>& eq_index, VecX& y);

}  // namespace tethys::detail
