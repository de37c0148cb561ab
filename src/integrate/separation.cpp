// A link freed: the state carried across, the parts' orbits (separation.hpp; theory.md 7.4).
#include "integrate/separation.hpp"

#include <algorithm>
#include <stdexcept>

#include "chain/passes.hpp"
#include "compile/compile.hpp"
#include "tethys/environment.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"

namespace tethys::detail {

namespace {

// (the layouts differ by the freed links' roots, and the states a cut tether's drive leaves)
void copySlice(const StateSlice& from, const StateSlice& to, const double* y, double* out) {
  if (to.empty()) return;
  if (from.size != to.size) throw std::logic_error("carriedState: the layouts do not match");
  std::copy(from.of(y), from.of(y) + from.size, to.of(out));
}

}  // namespace

VecX carriedState(const Model& before, const Model& after, double t, const double* y) {
  VecX out = VecX::Zero(after.stateSize());
  Workspace ws(before);
  computePositions(before, ws, t, y);
  computeVelocities(before, ws, y);
  for (int j = 0; j < after.numLinks(); ++j) {
    const int k = before.linkIndex(after.links[j].name);
    const LinkLayout& to = after.links[j].layout;
    // A part keeps its reference orbit; a new one starts on the reference of the part it came
    // from (the same orbit: its root's D_rel is its deviation plus an offset of exactly 0, with
    // a free first link), until its re-basing on its own centre of mass (theory.md 7.4). (A
    // cut's piece, which `before` does not have, comes from the tether before it.)
    const int source = k >= 0 ? k : before.linkIndex(after.links[j - 1].name);
    const int source_root = before.partRoot(source);
    if (to.part_reference.present())
      writeReferenceKey(to.part_reference, partReferenceKey(before, source_root, y), out.data());
    if (k < 0) continue;
    const LinkLayout& from = before.links[k].layout;
    if (to.hasRootState() && !from.hasRootState()) {  // released: where it is, how it moves
      const ReferenceOffset offset = partReferenceOffset(before, ws.data(), source_root);
      Vec3::Map(to.root_position.of(out.data())) = ws.data().links[k].D_rel - offset.position;
      Vec3::Map(to.root_velocity.of(out.data())) = ws.data().links[k].Ddot_rel - offset.velocity;
    } else {
      copySlice(from.root_position, to.root_position, y, out.data());
      copySlice(from.root_velocity, to.root_velocity, y, out.data());
    }
    copySlice(from.attitude, to.attitude, y, out.data());
    copySlice(from.modal, to.modal, y, out.data());
    copySlice(from.angular_rate, to.angular_rate, y, out.data());
    copySlice(from.modal_rate, to.modal_rate, y, out.data());
    copySlice(from.reel_length, to.reel_length, y, out.data());
    copySlice(from.reel_rate, to.reel_rate, y, out.data());
    copySlice(from.reel_integral, to.reel_integral, y, out.data());
    copySlice(from.reel_held, to.reel_held, y, out.data());
    copySlice(from.reel_lagged, to.reel_lagged, y, out.data());
    copySlice(from.pulse_end, to.pulse_end, y, out.data());
    copySlice(from.offset, to.offset, y, out.data());
    copySlice(from.offset_rate, to.offset_rate, y, out.data());
    copySlice(from.chart, to.chart, y, out.data());
  }
  copySlice({before.pinned_orbit.position.start, before.pinned_orbit.size()},
            {after.pinned_orbit.position.start, after.pinned_orbit.size()}, y, out.data());
  copySlice({before.reference.position.start, before.reference.size()},
            {after.reference.position.start, after.reference.size()}, y, out.data());
  return out;
}

std::vector<FiredEvent::PartOrbit> partOrbits(const Model& model, double t, const double* y) {
  Workspace ws(model);
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  const Invariants whole = computeInvariants(model, ws);
  const double mu = model.orbit.mu();
  std::vector<FiredEvent::PartOrbit> parts;
  for (int k = 0; k < model.numLinks(); k = model.partEnd(k)) {
    const Invariants inv = partInvariants(model, ws, k);
    const OrbitalElements e = elementsFromCartesian(mu, inv.r_cm, inv.v_cm);
    FiredEvent::PartOrbit& p = parts.emplace_back();
    p.root = model.links[k].name;
    p.mass = inv.mass;
    p.perigee_radius = e.perigeeRadius();
    p.apogee_radius = e.apogeeRadius();
    p.period = e.period(mu);
    p.velocity_change = inv.v_cm - whole.v_cm;  // (the momentum exchange, T 72)
  }
  return parts;
}

}  // namespace tethys::detail
