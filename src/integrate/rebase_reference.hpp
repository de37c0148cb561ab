// Re-basing a free chain's reference orbit between segments (private to the library: simulate
// calls it; docs/theory.md 11.6).
#pragma once

#include "tethys/dynamics.hpp"

namespace tethys {

/// Re-bases the reference orbit of the part whose root is `root` (0: the first part's, the
/// model's) at (t, y) on the osculating orbit of the part's centre of mass (a perturbed pinned
/// link's root), as simulate does between segments when the deviation from it grows
/// (referenceDeviation): the reference block and the root's deviation change, nothing physical
/// does (to rounding: an ulp of the orbit's radius). The energy and angular momentum deviations
/// keep counting from the original reference (their offsets are in the model's block).
/// Overwrites ws.
void rebaseReferenceOrbit(const Model& model, Workspace& ws, double t, double* y, int root = 0);

}  // namespace tethys
