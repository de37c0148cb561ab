// The reference orbit (docs/theory.md 11.6, 11.7): the Kepler orbit a free first link's (or a
// perturbed pinned one's) Encke state is the deviation from, carried in the state's last block
// so that the state alone says where everything is; and its re-basing on the osculating orbit
// of the centre of mass (or of the pinned root).
#include <cmath>

#include "passes.hpp"
#include "tethys/invariants.hpp"

namespace tethys {

namespace {

// The block's r, v and t0 as the key of the orbit they define.
std::array<double, 7> referenceKey(const ReferenceLayout& R, const double* y) {
  std::array<double, 7> key;
  for (int i = 0; i < 3; ++i) {
    key[i] = R.position.of(y)[i];
    key[3 + i] = R.velocity.of(y)[i];
  }
  key[6] = *R.epoch.of(y);
  return key;
}

std::array<double, 7> initialKey(const Model& model) {
  const OrbitState o = model.orbit.at(0.0);
  return {o.r.x(), o.r.y(), o.r.z(), o.v.x(), o.v.y(), o.v.z(), 0.0};
}

}  // namespace

void writeInitialReference(const Model& model, double* y) {
  const ReferenceLayout& R = model.reference;
  if (!R.present()) return;
  const std::array<double, 7> key = initialKey(model);
  for (int i = 0; i < 3; ++i) {
    R.position.of(y)[i] = key[i];
    R.velocity.of(y)[i] = key[3 + i];
  }
  *R.epoch.of(y) = 0.0;
  *R.energy_offset.of(y) = 0.0;
  Vec3::Map(R.angular_momentum_offset.of(y)).setZero();
}

namespace detail {

const KeplerOrbit& referenceOrbit(const Model& model, Workspace& ws, const double* y) {
  const ReferenceLayout& R = model.reference;
  if (!R.present()) return model.orbit;
  const std::array<double, 7> key = referenceKey(R, y);
  if (key == initialKey(model)) return model.orbit;  // not re-based: the model's own orbit
  if (key != ws.reference_key) {
    ws.reference_orbit = KeplerOrbit::fromState(model.orbit.mu(), Vec3(key[0], key[1], key[2]),
                                                Vec3(key[3], key[4], key[5]), key[6]);
    ws.reference_key = key;
  }
  return ws.reference_orbit;
}

}  // namespace detail

double referenceDeviation(const Model& model, Workspace& ws, double t, const double* y) {
  if (!model.reference.present()) return 0.0;
  if (model.pinned_orbit.present())
    return Vec3(Vec3::Map(model.pinned_orbit.position.of(y))).norm();
  computePositions(model, ws, t, y);
  Vec3 first_moment = Vec3::Zero();  // about the reference point
  double mass = 0.0;
  for (const detail::LinkCache& c : ws.links) {
    first_moment += c.m * c.D_rel + c.T * c.S_B;
    mass += c.m;
  }
  return first_moment.norm() / mass;
}

void rebaseReferenceOrbit(const Model& model, Workspace& ws, double t, double* y) {
  const ReferenceLayout& R = model.reference;
  if (!R.present()) return;
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  const LinkLayout& L = model.links[0].layout;
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const Invariants before = computeInvariants(model, ws);
  const OrbitState old_ref = ws.reference_state;
  // The osculating orbit at t of the centre of mass (free) or of the pinned root (T 63), as it
  // is now: r_ref + dr, v_ref + dv.
  const Vec3 r = pin.present() ? ws.orbit_state.r : before.r_cm;
  const Vec3 v = pin.present() ? ws.orbit_state.v : before.v_cm;
  const KeplerOrbit orbit = KeplerOrbit::fromState(model.orbit.mu(), r, v, t);
  const OrbitState new_ref = orbit.at(t);
  Vec3::Map(R.position.of(y)) = r;
  Vec3::Map(R.velocity.of(y)) = v;
  *R.epoch.of(y) = t;
  // The root's deviation from the new reference: the same absolute position and velocity.
  const StateSlice root_position = pin.present() ? pin.position : L.root_position;
  const StateSlice root_velocity = pin.present() ? pin.velocity : L.root_velocity;
  Vec3::Map(root_position.of(y)) += old_ref.r - new_ref.r;
  Vec3::Map(root_velocity.of(y)) += old_ref.v - new_ref.v;
  // What the deviations of E and H lose to the new reference, kept in the offsets (T 47).
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const Invariants after = computeInvariants(model, ws);
  *R.energy_offset.of(y) += before.energy_deviation - after.energy_deviation;
  Vec3::Map(R.angular_momentum_offset.of(y)) +=
      before.angular_momentum_deviation - after.angular_momentum_deviation;
}

}  // namespace tethys
