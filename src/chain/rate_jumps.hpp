// The velocity jumps of the chain (private to the library): what happens to the state at a
// breakpoint of the prescribed profiles, between two integration segments.
#pragma once

#include "tethys/dynamics.hpp"

namespace tethys::detail {

/// Velocity jump at a time where prescribed length rates jump (the ends of a linear or
/// exponential deployment; docs/theory.md 5): the reel's impulse acts on the lengths only, so
/// the generalized momenta of the free coordinates are continuous, M dv = -(dp/dldot) dldot,
/// solved by the same O(N) sweep as the accelerations. The state before the jump is evaluated
/// with the profiles' limits from before t. Updates the velocities in y; returns true if
/// anything jumped.
bool applyRateJumps(const Model& model, Workspace& ws, double t, double* y);

}  // namespace tethys::detail
