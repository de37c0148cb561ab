// The reference orbits' re-basing on the osculating orbit of their part's centre of mass (or of
// the pinned root), docs/theory.md 11.6-11.7 and 7.4: an event of the run loop between two
// integration segments, which keeps the invariants' deviations counting from the original
// reference.
#include "integrate/rebase_reference.hpp"
#include "chain/passes.hpp"
#include "tethys/invariants.hpp"
#include "tethys/simulate.hpp"

namespace tethys {

void rebaseReferenceOrbit(const Model& model, Workspace& ws, double t, double* y, int root) {
  const ReferenceLayout& R = root > 0 ? model.links[root].layout.part_reference : model.reference;
  if (!R.present()) return;
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  const bool pinned_root = root == 0 && pin.present();
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const bool offsets = model.reference.present();  // (T 47: the model's block keeps them)
  const Invariants before = offsets ? computeInvariants(model, ws) : Invariants{};
  const Invariants part = partInvariants(model, ws, root);
  const OrbitState old_ref =
      root > 0 ? ws.data().links[root].part_reference.state : ws.data().reference_state;
  // The osculating orbit at t of the part's centre of mass (free) or of the pinned root (T 63),
  // as it is now: r_ref + dr, v_ref + dv.
  const Vec3 r = pinned_root ? ws.data().orbit_state.r : part.r_cm;
  const Vec3 v = pinned_root ? ws.data().orbit_state.v : part.v_cm;
  const KeplerOrbit orbit = KeplerOrbit::fromState(model.orbit.mu(), r, v, t);
  const OrbitState new_ref = orbit.at(t);
  detail::writeReferenceKey(R, {r.x(), r.y(), r.z(), v.x(), v.y(), v.z(), t}, y);
  // The root's deviation from the new reference: the same absolute position and velocity. The
  // first part's pinned root, or its free one; a separated part's root. (The other parts' roots
  // count from their own references: their D_rel keep their values, by their offsets.)
  auto shift = [&](const StateSlice& position, const StateSlice& velocity) {
    Vec3::Map(position.of(y)) += old_ref.r - new_ref.r;
    Vec3::Map(velocity.of(y)) += old_ref.v - new_ref.v;
  };
  if (pinned_root)
    shift(pin.position, pin.velocity);
  else
    shift(model.links[root].layout.root_position, model.links[root].layout.root_velocity);
  // What the deviations of E and H lose to the new reference, kept in the offsets (T 47): the
  // first part's re-basing moves the point every part's positions count from; a separated
  // part's changes them by rounding only.
  if (!offsets) return;
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const Invariants after = computeInvariants(model, ws);
  *model.reference.energy_offset.of(y) += before.energy_deviation - after.energy_deviation;
  Vec3::Map(model.reference.angular_momentum_offset.of(y)) +=
      before.angular_momentum_deviation - after.angular_momentum_deviation;
}

}  // namespace tethys
