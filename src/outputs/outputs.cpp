// Output quantities, computed only at output times (allocation allowed here).
#include "tethys/outputs.hpp"
#include "chain/length_equation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mechanics/gravity.hpp"
#include "mechanics/links.hpp"
#include "outputs/place.hpp"
#include "tethys/checkpoint.hpp"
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

namespace {

// A bead tether's outputs (theory.md 15): its deflections from the chord (the line from the
// exit to the tip, in the frame of T 1 with x along it), the segments' strains and the end
// segments' tensions (no modes: no push at the ends, T 93).
TetherOutputs beadOutputs(const TetherModel& tm, const detail::BeadCache& bc) {
  TetherOutputs o;
  const detail::BeadSegments& sg = bc.segments;
  const int n = tm.beads;
  const Vec3 tip = bc.offset.col(n - 1);
  o.stretch_tip = (sg.strain.array() + 1.0).sum() * bc.l / n - bc.l;
  const Mat3 chord = detail::beadChordFrame(tip);
  auto transverse = [&](double xi, double& v, double& w) {
    const Vec3 p = detail::beadPointAt(bc.offset, xi);
    v = p.dot(chord.col(1));
    w = p.dot(chord.col(2));
  };
  transverse(0.5, o.inplane_mid, o.outplane_mid);
  transverse(0.25, o.inplane_quarter, o.outplane_quarter);
  transverse(0.75, o.inplane_3quarter, o.outplane_3quarter);
  o.end_force_base = o.tension_base = o.reel_force = sg.tension[0];
  o.end_force_tip = o.tension_tip = sg.tension[n - 1];
  o.strain_tension_base = tm.ea * sg.strain[0];
  o.strain_tension_tip = tm.ea * sg.strain[n - 1];
  o.min_strain = sg.strain.minCoeff();
  o.slack_fraction = static_cast<double>((sg.strain.array() <= 0.0).count()) / n;
  return o;  // (a constant length: no reel power)
}

}  // namespace

TetherOutputs tetherOutputs(const Model& model, const Workspace& ws, int k) {
  const LinkModel& lm = model.links[k];
  const TetherModel& tm = lm.tether;
  if (lm.isBeads()) return beadOutputs(tm, ws.data().links[k].beads);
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
  o.slack_fraction = detail::slackFraction(mi, delta, tc.l);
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
  o.end_force_tip = model.hasChild(k) ? -ws.data().links[k + 1].lambda.dot(tip_tangent)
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
  if (tm.beads == 0 && tm.modal().nx == 0)
    return !(o.end_force_base > 0.0 && o.end_force_tip > 0.0);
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
    if (model.links[k].actuatedBody()) {  // thrusters and attitude hold (theory.md 5.8)
      const detail::BodyActuation& a = c.actuation;
      P += detail::bodyActuationPower(a, c.Ddot, c.omega_B);
      // Pinned: in the frame turning at n about z, whose E - n H_z the balance follows.
      if (model.pinned())
        P -= model.orbit.meanMotion() * (c.D.cross(a.force) + c.T * a.torque_B).z();
    }
  }
  return P;
}

double environmentPower(const Workspace& ws) {
  double P = 0.0;
  for (const LinkCache& c : ws.data().links) P += c.environment.power;
  return P;
}

namespace {

// The local orbital frame's orbit: the pinned link's, or the centre of mass's (osculating), of
// the system or of the part whose root is `root` (theory.md 7.4).
OrbitState frameOrbit(const Model& model, const Workspace& ws, const Invariants& inv,
                      int root = 0) {
  if (root == 0 && model.pinned()) return ws.data().orbit_state;
  return OrbitState{inv.r_cm, inv.v_cm, Vec3::Zero()};
}

// The orbital frame's angular velocity w = h / r^2 (P axes; T 67).
Vec3 frameRate(const OrbitState& o) {
  return o.r.cross(o.v) / o.r.squaredNorm();
}

// The line e = L^T T i of link c relative to L, which turns at w = h / r^2 (P axes), and its
// in-plane angle continued from `previous` at dt before (docs/theory.md T 67, T 68).
LinkAngles linkAngles(const Mat3& L, const Vec3& w, const LinkModel& lm, const LinkCache& c,
                      const LinkAngles* previous, double dt) {
  Vec3 x = c.T.col(0), xdot = (c.T * c.omega_B).cross(x);
  if (lm.isBeads()) {  // the chord from the exit to the tip (theory.md 15)
    x = c.p_B.normalized();
    xdot = detail::beadChordRate(c.p_B, c.pdot_B);
  }
  const Vec3 e = L.transpose() * x;
  const Vec3 edot = L.transpose() * (xdot - w.cross(x));
  LinkAngles a;
  const double in_plane_sq = e.x() * e.x() + e.y() * e.y();
  a.pitch = std::atan2(e.y(), e.x());
  a.roll = std::asin(std::clamp(-e.z(), -1.0, 1.0));
  a.from_vertical = std::atan2(std::hypot(e.y(), e.z()), e.x());
  a.pitch_rate = in_plane_sq > 0.0 ? (e.x() * edot.y() - e.y() * edot.x()) / in_plane_sq : 0.0;
  if (previous) {  // the branch nearest the trapezoidal prediction (T 68)
    const double predicted = previous->pitch + 0.5 * (previous->pitch_rate + a.pitch_rate) * dt;
    a.pitch += 2.0 * kPi * std::round((predicted - a.pitch) / (2.0 * kPi));
  }
  return a;
}

}  // namespace

OutputState outputState(const Model& model, const Workspace& ws, double t,
                        const OutputState* previous) {
  OutputState s;
  s.t = t;
  s.inv = computeInvariants(model, ws);
  const OrbitState o = frameOrbit(model, ws, s.inv);
  s.L = orbitalFrame(o.r, o.v);
  const int n = model.numLinks();
  std::vector<Vec3> part_rates;  // (a split system's: each part's frame turns at its own rate)
  const bool split = model.partEnd(0) < n;
  for (int k = 0; split && k < n; k = model.partEnd(k)) {
    OutputState::Part& p = s.parts.emplace_back();
    p.root = k;
    p.inv = partInvariants(model, ws, k);
    const OrbitState po = frameOrbit(model, ws, p.inv, k);
    p.L = orbitalFrame(po.r, po.v);
    part_rates.push_back(frameRate(po));
    s.part_of.resize(model.partEnd(k), static_cast<int>(s.parts.size()) - 1);
  }
  const Vec3 w = frameRate(o);  // L's angular velocity (T 67)
  const bool continues = previous && static_cast<int>(previous->angles.size()) == n;
  s.angles.resize(n);
  s.tethers.resize(n);
  for (int k = 0; k < n; ++k) {
    s.angles[k] =
        linkAngles(s.frameOf(k), s.parts.empty() ? w : part_rates[s.part_of[k]], model.links[k],
                   ws.data().links[k], continues ? &previous->angles[k] : nullptr,
                   continues ? t - previous->t : 0.0);
    if (model.links[k].isTether()) s.tethers[k] = tetherOutputs(model, ws, k);
  }
  return s;
}

AngleHistory angleHistory(const OutputState& state) {
  return {state.t, state.angles};
}

OutputState continuedFrom(const AngleHistory& history) {
  OutputState s;
  s.t = history.t;
  s.angles = history.angles;
  return s;
}

Mat3 localOrbitalFrame(const Model& model, const Workspace& ws, const Invariants& inv) {
  const OrbitState o = frameOrbit(model, ws, inv);
  return orbitalFrame(o.r, o.v);
}

}  // namespace tethys
