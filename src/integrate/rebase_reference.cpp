// The reference orbit's re-basing on the osculating orbit of the centre of mass (or of the
// pinned root), docs/theory.md 11.6-11.7: an event of the run loop between two integration
// segments, which keeps the invariants' deviations counting from the original reference.
#include "integrate/rebase_reference.hpp"
#include "chain/passes.hpp"
#include "tethys/invariants.hpp"
#include "tethys/simulate.hpp"

namespace tethys {

void rebaseReferenceOrbit(const Model& model, Workspace& ws, double t, double* y) {
  const ReferenceLayout& R = model.reference;
  if (!R.present()) return;
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const Invariants before = computeInvariants(model, ws);
  const OrbitState old_ref = ws.data().reference_state;
  // The osculating orbit at t of the centre of mass (free) or of the pinned root (T 63), as it
  // is now: r_ref + dr, v_ref + dv.
  const Vec3 r = pin.present() ? ws.data().orbit_state.r : before.r_cm;
  const Vec3 v = pin.present() ? ws.data().orbit_state.v : before.v_cm;
  const KeplerOrbit orbit = KeplerOrbit::fromState(model.orbit.mu(), r, v, t);
  const OrbitState new_ref = orbit.at(t);
  Vec3::Map(R.position.of(y)) = r;
  Vec3::Map(R.velocity.of(y)) = v;
  *R.epoch.of(y) = t;
  // The roots' deviations from the new reference: the same absolute positions and velocities.
  // The pinned root's (the free roots of released bodies count from it: theory.md 7.4), or
  // every free root's (link 0, the bodies released).
  auto shift = [&](const StateSlice& position, const StateSlice& velocity) {
    Vec3::Map(position.of(y)) += old_ref.r - new_ref.r;
    Vec3::Map(velocity.of(y)) += old_ref.v - new_ref.v;
  };
  if (pin.present())
    shift(pin.position, pin.velocity);
  else
    for (const LinkModel& lm : model.links)
      if (lm.layout.hasRootState()) shift(lm.layout.root_position, lm.layout.root_velocity);
  // What the deviations of E and H lose to the new reference, kept in the offsets (T 47).
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const Invariants after = computeInvariants(model, ws);
  *R.energy_offset.of(y) += before.energy_deviation - after.energy_deviation;
  Vec3::Map(R.angular_momentum_offset.of(y)) +=
      before.angular_momentum_deviation - after.angular_momentum_deviation;
}

}  // namespace tethys
