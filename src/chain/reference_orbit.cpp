// The reference orbit (docs/theory.md 11.6, 11.7): the Kepler orbit a free first link's (or a
// perturbed pinned one's) Encke state is the deviation from, carried in the state's last block
// so that the state alone says where everything is (its re-basing: integrate/rebase_reference.cpp).
#include <cmath>

#include "chain/passes.hpp"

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

namespace detail {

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

const KeplerOrbit& referenceOrbit(const Model& model, Workspace& ws, const double* y) {
  const ReferenceLayout& R = model.reference;
  if (!R.present()) return model.orbit;
  const std::array<double, 7> key = referenceKey(R, y);
  if (key == initialKey(model)) return model.orbit;  // not re-based: the model's own orbit
  if (key != ws.data().reference_key) {
    ws.data().reference_orbit = KeplerOrbit::fromState(
        model.orbit.mu(), Vec3(key[0], key[1], key[2]), Vec3(key[3], key[4], key[5]), key[6]);
    ws.data().reference_key = key;
  }
  return ws.data().reference_orbit;
}

double referenceDeviation(const Model& model, Workspace& ws, double t, const double* y) {
  if (!model.reference.present()) return 0.0;
  if (model.pinned_orbit.present())
    return Vec3(Vec3::Map(model.pinned_orbit.position.of(y))).norm();
  computePositions(model, ws, t, y);
  Vec3 first_moment = Vec3::Zero();  // about the reference point
  double mass = 0.0;
  for (const detail::LinkCache& c : ws.data().links) {
    first_moment += c.m * c.D_rel + c.T * c.S_B;
    mass += c.m;
  }
  return first_moment.norm() / mass;
}

}  // namespace detail

}  // namespace tethys
