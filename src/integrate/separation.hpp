// A body released from the tether it hangs from (private to the library; docs/theory.md 7.4):
// the model's structure after it, and the state carried across.
#pragma once

#include <vector>

#include "tethys/dynamics.hpp"
#include "tethys/events.hpp"

namespace tethys::detail {

/// Link k flies free from now on with what hangs below it: it becomes a root (its position and
/// velocity become states: theory.md 1). A body (a release) leaves the tether above it with a
/// free end; a tether (cut at its root) leaves its deployer, whose stowed rest stays on it (the
/// tether's length must be held: a cut locks it first), and its attachment's drive. The state's
/// layout is laid out again. Throws SpecError (key "release") if k hangs from nothing.
void freeLink(Model& model, int k);

/// The state of `after` at t from the state y of `before`, whose structure `after` shares but
/// for the bodies released between them: every link's coordinates, rates and actuator states,
/// the orbit blocks and the charts as they were; a released body's root position and velocity
/// from where it is and how it moves (relative to the chain's origin orbit, as a free root's
/// are). Nothing moves: the release changes the state's meaning, not the motion.
VecX carriedState(const Model& before, const Model& after, double t, const double* y);

/// Every part of the system at (t, y) (theory.md 7.4), by its root: its mass and the osculating
/// orbit of its centre of mass (the point mass's), and its centre of mass's velocity less the
/// whole system's (a release's momentum exchange).
std::vector<FiredEvent::PartOrbit> partOrbits(const Model& model, double t, const double* y);

}  // namespace tethys::detail
