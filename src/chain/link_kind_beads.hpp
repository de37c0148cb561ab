// A bead tether's parts of the chain's per-link steps (link_kinds.hpp; docs/theory.md 15),
// inline: the steps of the hot path call them once per link and evaluation.
#pragma once

#include "chain/link_kinds.hpp"
#include "compile/compile.hpp"
#include "environment/environment_forces.hpp"
#include "mechanics/link_beads.hpp"

namespace tethys::detail {

inline void BeadsKind::allocate(const LinkModel& lm, LinkCache& c) {
  const int n = lm.tether.beads;
  BeadCache& bc = c.beads;
  bc.offset = Mat3X::Zero(3, n);
  bc.rel_velocity = Mat3X::Zero(3, n);
  bc.segments.strain = VecX::Zero(n);
  bc.segments.strain_rate = VecX::Zero(n);
  bc.segments.tension = VecX::Zero(n);
  bc.segments.direction = Mat3X::Zero(3, n);
  c.diagonal_mass = true;
  c.point_diag.assign(n + 1, Mat3::Zero());
  c.point_off.assign(n, Mat3::Zero());
  c.point_pivot.resize(n + 1);
  c.point_gain.assign(n + 1, Mat3::Zero());
  c.B.setZero();
  c.B.rightCols<3>().setIdentity();  // the tip joint moves with the last bead (T 95)
}

inline void BeadsKind::positions(const Model& model, WorkspaceData& ws, int k, const double* y) {
  const LinkModel& lm = model.links[k];
  LinkCache& c = ws.links[k];
  BeadCache& bc = c.beads;
  const int n = lm.tether.beads;
  bc.l = tetherLength(lm, ws.t, y, ws.side).value;
  c.tether.l = bc.l;  // (the role's length, which outputs read: constant, T 91)
  c.tether.ldot = c.tether.lddot = 0.0;
  bc.masses = beadMasses(lm.tether, bc.l);
  bc.offset = Eigen::Map<const Mat3X>(lm.layout.bead_offset.of(y), 3, n);
  c.T.setIdentity();  // (the link's frame is P)
  // Mass and first moment about D (the exit's mass sits at D itself): the centre of mass the
  // invariants and the geometry take. (Its second moments: no step reads them, T 94.)
  c.m = lm.tether.density * bc.l;
  c.S_B.setZero();
  for (int j = 0; j < n; ++j) c.S_B += bc.masses.of(j + 1, n) * bc.offset.col(j);
  c.p_B = bc.offset.col(n - 1);  // the tip: the last bead
  c.pddot_presc_B.setZero();
}

inline void BeadsKind::velocities(const LinkModel& lm, const double* rates, LinkCache& c) {
  const int n = lm.tether.beads;
  BeadCache& bc = c.beads;
  bc.rel_velocity = Eigen::Map<const Mat3X>(rates, 3, n);
  c.omega_B.setZero();
  c.pdot_B = bc.rel_velocity.col(n - 1);
  for (int j = 0; j < n; ++j) c.v.segment<3>(3 + 3 * j) = c.Ddot + bc.rel_velocity.col(j);
  beadSegments(lm.tether, bc.l, bc.offset, bc.rel_velocity, bc.segments);
}

inline void BeadsKind::terms(const Model& model, WorkspaceData& ws, int k) {
  const LinkModel& lm = model.links[k];
  LinkCache& c = ws.links[k];
  const BeadCache& bc = c.beads;
  const BeadSegments& sg = bc.segments;
  const int n = lm.tether.beads;
  const double mu = model.orbit.mu();
  const Vec3 r_exit = ws.orbit_state.r + c.D_rel;
  for (int j = 0; j <= n; ++j) {
    const double m = bc.masses.of(j, n);
    c.M.diagonal().segment<3>(3 * j).setConstant(m);  // (T 92; the solve reads bc.masses)
    // Point j's gravity (the point mass's) and the segments on either side of it (T 94).
    const Vec3 r = j == 0 ? r_exit : Vec3(r_exit + bc.offset.col(j - 1));
    Vec3 f = -mu * m / (r.squaredNorm() * r.norm()) * r;
    if (j < n) f += sg.tension[j] * sg.direction.col(j);  // the segment beyond pulls outward
    if (j > 0) f -= sg.tension[j - 1] * sg.direction.col(j - 1);
    c.h.segment<3>(3 * j) = f;
  }
  // The environment's forces at its points (theory.md 11.3, T 94a).
  c.environment = model.environment.enabled
                      ? beadEnvironment(model.environment, ws.environment, lm.tether, c, bc, c)
                      : LinkEnvironment{};
}

inline void BeadsKind::coordinateRates(const LinkLayout& L, const LinkCache& c, const double* y,
                                       double* ydot) {
  const int n3 = L.bead_offset.size;
  const double* w = L.bead_velocity.of(y);
  double* sdot = L.bead_offset.of(ydot);
  double* wdot = L.bead_velocity.of(ydot);
  for (int i = 0; i < n3; ++i) {
    sdot[i] = w[i];
    wdot[i] -= c.vdot[i % 3];  // udot_j - Dddot (wdot held udot_j: writeLinkDerivative)
  }
}

inline void BeadsKind::view(const LinkCache& c, LinkView& v) {
  v.length = c.beads.l;
  // Its line is the chord from the exit to the tip, turning with it, so that its pitch and roll
  // read as a tether's.
  v.attitude = beadChordFrame(c.p_B);
  v.angular_velocity_B =
      v.attitude.transpose() * v.attitude.col(0).cross(beadChordRate(c.p_B, c.pdot_B));
}

}  // namespace tethys::detail
