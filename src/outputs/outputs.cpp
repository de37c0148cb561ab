// Output quantities, computed only at output times (allocation allowed here).
#include "tethys/outputs.hpp"
#include "chain/length_equation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mechanics/gravity.hpp"
#include "mechanics/links.hpp"
#include "outputs/place.hpp"
#include "tethys/orbit.hpp"

namespace tethys {

namespace detail {

Geodetic placeOf(const Model& model, double t, const Vec3& r_P) {
  if (model.environment.enabled)
    return geodeticFromEcef(model.environment.ecefFromP(model.eci_from_P, t) * r_P);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, r_P.norm() - kEarthRadius};
}

}  // namespace detail

Vec3 stowedVelocity(const Model& model, const Workspace& ws, int k) {
  const LinkCache& p = ws.data().links[k - 1];
  const RigidModel& deployer = model.links[k - 1].rigid;
  if (deployer.deploys_tether != k) return ws.data().links[k].Ddot;  // (no reel: never used)
  return p.Ddot + p.T * p.omega_B.cross(deployer.stow_point_B);
}

Vec3 jointForce(const Model& model, const Workspace& ws, int k) {
  const LinkCache& c = ws.data().links[k];
  if (!model.links[k].isTether() || c.tether.ldot == 0.0) return c.lambda;
  // The multiplier of a deploying tether's root also carries the momentum rho ldot v_s that the
  // deployer's Lagrangian gives the stowed tether it pays out (T 19).
  return c.lambda - model.links[k].tether.density * c.tether.ldot * stowedVelocity(model, ws, k);
}

TetherOutputs tetherOutputs(const Model& model, const Workspace& ws, int k) {
  const LinkModel& lm = model.links[k];
  const TetherModel& tm = lm.tether;
  const ModalIntegrals& mi = tm.modal();
  const LinkCache& c = ws.data().links[k];
  const TetherCache& tc = c.tether;
  const int nx = mi.nx, ny = mi.ny, nz = mi.nz;
  TetherOutputs o;
  for (int j = 0; j < nx; ++j) o.stretch_tip += shapeU(j, 1.0) * tc.delta[mi.modeX(j)];
  // The transverse deflections (v, w) at xi.
  auto transverse = [&](double xi, double& v, double& w) {
    v = w = 0.0;
    for (int j = 0; j < ny; ++j) v += shapeV(j, xi) * tc.delta[mi.modeY(j)];
    for (int j = 0; j < nz; ++j) w += shapeV(j, xi) * tc.delta[mi.modeZ(j)];
  };
  transverse(0.5, o.inplane_mid, o.outplane_mid);
  transverse(0.25, o.inplane_quarter, o.outplane_quarter);
  transverse(0.75, o.inplane_3quarter, o.outplane_3quarter);
  const double* delta = tc.delta.data();
  o.strain_tension_base = tm.ea * detail::probeStrain(mi, delta, tc.l, 0);
  o.strain_tension_tip = tm.ea * detail::probeStrain(mi, delta, tc.l, mi.numProbes() - 1);
  o.min_strain = detail::minProbeStrain(mi, delta, tc.l, nullptr);
  // End forces from the joint forces (docs/theory.md 4.3, T 19-T 21): what load cells at the
  // deployer exit and at the tip body would read. Tangents at the ends, P axes.
  // s0 = T (i + Phi'(0) delta / l) and Rdot(0) = Ddot + ldot s0, the velocity of the material
  // entering at the root.
  const Vec3 s0 = c.T * detail::endTangent(mi, tc, 0);
  const Vec3 Rdot0 = c.Ddot + tc.ldot * s0;
  const Vec3 root_tangent = s0.normalized();
  const Vec3 tip_tangent = (c.T * detail::endTangent(mi, tc, 1)).normalized();
  o.end_force_base = (tm.density * tc.ldot * Rdot0 - c.lambda).dot(root_tangent);
  o.reel_force = -jointForce(model, ws, k).dot(root_tangent);
  o.end_force_tip = k + 1 < model.numLinks() ? -ws.data().links[k + 1].lambda.dot(tip_tangent)
                                             : ws.data().loads[k].force.dot(tip_tangent);
  // A cable's load cell reads a pull or nothing (T 20a).
  o.tension_base = tm.tension_only ? std::max(o.end_force_base, 0.0) : o.end_force_base;
  o.tension_tip = tm.tension_only ? std::max(o.end_force_tip, 0.0) : o.end_force_tip;
  if (tm.tension_only) o.end_push = std::max(0.0, -std::min(o.end_force_base, o.end_force_tip));

  o.length_force = detail::lengthForce(model, ws, k);
  o.reel_power = o.length_force * tc.ldot;
  return o;
}
bool isSlack(const TetherModel& tm, const TetherOutputs& o) {
  // An inextensible tether (no longitudinal mode) has no strain: its tension is the constraint
  // force, slack when it would push.
  if (tm.modal().nx == 0) return !(o.end_force_base > 0.0 && o.end_force_tip > 0.0);
  return o.min_strain <= 0.0;
}

double prescribedPower(const Model& model, const Workspace& ws,
                       const std::vector<TetherOutputs>* tethers) {
  double P = 0.0;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkCache& c = ws.data().links[k];
    if (model.links[k].isTether())
      P += tethers ? (*tethers)[k].reel_power : tetherOutputs(model, ws, k).reel_power;
    if (k > 0 && !model.links[k - 1].isTether()) {
      const LinkCache& p = ws.data().links[k - 1];
      P += c.lambda.dot(p.T * p.pdot_B);  // offset drive: joint force times relative velocity
    }
  }
  return P;
}

double environmentPower(const Workspace& ws) {
  double P = 0.0;
  for (const LinkCache& c : ws.data().links) P += c.environment.power;
  return P;
}

OutputState outputState(const Model& model, const Workspace& ws) {
  OutputState s;
  s.inv = computeInvariants(model, ws);
  s.L = localOrbitalFrame(model, ws, s.inv);
  s.tethers.resize(model.numLinks());
  for (int k = 0; k < model.numLinks(); ++k)
    if (model.links[k].isTether()) s.tethers[k] = tetherOutputs(model, ws, k);
  return s;
}

Mat3 localOrbitalFrame(const Model& model, const Workspace& ws, const Invariants& inv) {
  Vec3 r = inv.r_cm, v = inv.v_cm;
  if (model.pinned()) {
    r = ws.data().orbit_state.r;
    v = ws.data().orbit_state.v;
  }
  return orbitalFrame(r, v);
}

}  // namespace tethys
