// A link freed by a release or a cut (private to the library; docs/theory.md 7.4): the state
// carried across to the model's new structure, and the parts' orbits after it.
#pragma once

#include <vector>

#include "tethys/dynamics.hpp"
#include "tethys/events.hpp"

namespace tethys::detail {

/// The state of `after` at t from the state y of `before`, whose structure `after` shares but
/// for the links freed between them: every link's coordinates, rates and actuator states (by
/// its name), the orbit blocks and the charts as they were; a freed link's root position and
/// velocity from where it is and how it moves (its deviation from its part's reference orbit,
/// as a free root's are; a new part's reference is the one of the part it came from). Nothing
/// moves: a release changes the state's meaning, not the motion. (A piece of a tether cut within,
/// which `before` does not have, is left 0: cutWithinState.)
VecX carriedState(const Model& before, const Model& after, double t, const double* y);

/// The state of `after`, which a cut at at_xi within tether k of `before` made (theory.md 7.4,
/// T 73), at t from before's state y: every other link's as carriedState gives it; each piece
/// on the line between its ends, which stay where they were, with its modes the least-squares
/// fit of its shape; and the velocities those of the mass-metric projection of every material
/// point's velocity on the new model's (the momentum of every motion the new model holds, its
/// translations and, with as many out-of-plane as in-plane modes, its rotations, is kept).
VecX cutWithinState(const Model& before, const Model& after, int k, double at_xi, double t,
                    const double* y);

/// Every part of the system at (t, y) (theory.md 7.4), by its root: its mass and the osculating
/// orbit of its centre of mass (the point mass's), and its centre of mass's velocity less the
/// whole system's (a release's momentum exchange).
std::vector<FiredEvent::PartOrbit> partOrbits(const Model& model, double t, const double* y);

}  // namespace tethys::detail
