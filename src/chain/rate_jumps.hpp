// The velocity jumps of the chain (private to the library): what happens to the state at a
// breakpoint of the prescribed profiles, between two integration segments.
#pragma once

#include <vector>

#include "tethys/dynamics.hpp"

namespace tethys::detail {

/// Velocity jump at a time where prescribed length rates jump (the ends of a linear or
/// exponential deployment; docs/theory.md 5): the reel's impulse acts on the lengths only, so
/// the generalized momenta of the free coordinates are continuous, M dv = -(dp/dldot) dldot,
/// solved by the same O(N) sweep as the accelerations. The state before the jump is evaluated
/// with the profiles' limits from before t. Updates the velocities in y; returns true if
/// anything jumped.
bool applyRateJumps(const Model& model, Workspace& ws, double t, double* y);

/// The same for given jumps of the length rates [m/s], one per link (0 for rigid links and for
/// tethers that do not jump), from the state at (t, y) evaluated with `side`: the free
/// coordinates' momenta are kept, and a controlled reel's rate state jumps with its tether.
void applyLengthRateJumps(const Model& model, Workspace& ws, double t, double* y, ProfileSide side,
                          const std::vector<double>& jumps);

/// The chain's response to generalized impulses on the terms of the last computeLinkTerms (M and
/// B of its state y): each link's h holds the impulse on its velocity coordinates and gamma the
/// jump of its joint's velocity (both 0 for none). The velocities in y change by the jump that
/// keeps the joints and gives every free coordinate's momentum its impulse, by the sweep of
/// the accelerations (T 17).
void applyImpulses(const Model& model, Workspace& ws, double* y);

}  // namespace tethys::detail
