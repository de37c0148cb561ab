// The reference orbits (docs/theory.md 11.6, 11.7, 7.4): the Kepler orbit a free first link's (or
// a perturbed pinned one's) Encke state is the deviation from, and each separated part's own,
// carried in the state's reference blocks so that the state alone says where everything is
// (their re-basing: integrate/rebase_reference.cpp).
#include <cmath>

#include "chain/passes.hpp"

namespace tethys {

using detail::ReferenceKey;

namespace {

// The block's r, v and t0 as the key of the orbit they define.
ReferenceKey blockKey(const ReferenceLayout& R, const double* y) {
  ReferenceKey key;
  for (int i = 0; i < 3; ++i) {
    key[i] = R.position.of(y)[i];
    key[3 + i] = R.velocity.of(y)[i];
  }
  key[6] = *R.epoch.of(y);
  return key;
}

ReferenceKey initialKey(const Model& model) {
  const OrbitState o = model.orbit.at(0.0);
  return {o.r.x(), o.r.y(), o.r.z(), o.v.x(), o.v.y(), o.v.z(), 0.0};
}

// The orbit of a key: the model's own until a re-basing (its key is the initial one), then the
// osculating orbit of the key's r and v at its epoch (cached).
const KeplerOrbit& orbitOfKey(const Model& model, const ReferenceKey& key,
                              detail::ReferenceCache& cache) {
  if (key == initialKey(model)) return model.orbit;
  if (key != cache.key) {
    cache.orbit = KeplerOrbit::fromState(model.orbit.mu(), Vec3(key[0], key[1], key[2]),
                                         Vec3(key[3], key[4], key[5]), key[6]);
    cache.key = key;
  }
  return cache.orbit;
}

}  // namespace

namespace detail {

ReferenceKey partReferenceKey(const Model& model, int root, const double* y) {
  if (root > 0) return blockKey(model.links[root].layout.part_reference, y);
  return model.reference.present() ? blockKey(model.reference, y) : initialKey(model);
}

void writeReferenceKey(const ReferenceLayout& R, const ReferenceKey& key, double* y) {
  for (int i = 0; i < 3; ++i) {
    R.position.of(y)[i] = key[i];
    R.velocity.of(y)[i] = key[3 + i];
  }
  *R.epoch.of(y) = key[6];
}

void writeInitialReference(const Model& model, double* y) {
  const ReferenceKey key = initialKey(model);
  const ReferenceLayout& R = model.reference;
  if (R.present()) {
    writeReferenceKey(R, key, y);
    *R.energy_offset.of(y) = 0.0;
    Vec3::Map(R.angular_momentum_offset.of(y)).setZero();
  }
  for (int k : model.separated_roots)
    writeReferenceKey(model.links[k].layout.part_reference, key, y);
}

OrbitState referenceStateAt(const Model& model, WorkspaceData& ws, double t, const double* y) {
  return orbitOfKey(model, partReferenceKey(model, 0, y), ws.reference).at(t);
}

void partReferencesAt(const Model& model, WorkspaceData& ws, double t, const double* y) {
  for (int k : model.separated_roots) {
    PartReference& p = ws.links[k].part_reference;
    p.state = orbitOfKey(model, partReferenceKey(model, k, y), p.cache).at(t);
    p.offset_position = p.state.r - ws.orbit_state.r;
    p.offset_velocity = p.state.v - ws.orbit_state.v;
  }
}

ReferenceOffset partReferenceOffset(const Model& model, const WorkspaceData& ws, int root) {
  if (root > 0 && model.links[root].layout.part_reference.present()) {
    const PartReference& p = ws.links[root].part_reference;
    return {p.offset_position, p.offset_velocity};
  }
  return {ws.reference_state.r - ws.orbit_state.r, ws.reference_state.v - ws.orbit_state.v};
}

double referenceDeviation(const Model& model, Workspace& ws, double t, const double* y, int root) {
  if (root == 0 && !model.reference.present()) return 0.0;
  if (root == 0 && model.pinned_orbit.present())
    return Vec3(Vec3::Map(model.pinned_orbit.position.of(y))).norm();
  computePositions(model, ws, t, y);
  Vec3 first_moment = Vec3::Zero();  // about the chain's reference point
  double mass = 0.0;
  for (int k = root; k < model.partEnd(root); ++k) {
    const LinkCache& c = ws.data().links[k];
    first_moment += c.m * c.D_rel + c.T * c.S_B;
    mass += c.m;
  }
  if (root > 0) first_moment -= mass * ws.data().links[root].part_reference.offset_position;
  return first_moment.norm() / mass;
}

}  // namespace detail

}  // namespace tethys
