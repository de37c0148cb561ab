// Energies and momenta. Every link's contribution is split into the reference-orbit part (mass
// times the orbit's specific energy and angular momentum) and the part of the motion relative
// to the reference orbit, which is computed from relative positions and velocities only.
#include "tethys/invariants.hpp"
#include "chain/workspace.hpp"

#include "compile/link_kind.hpp"
#include "mechanics/gravity.hpp"
#include "mechanics/links.hpp"
#include "tethys/environment.hpp"

namespace tethys {

namespace {

// 1/|r + d| - 1/|r| without cancellation.
double inverseDistanceChange(const Vec3& r, const Vec3& d) {
  const double a = r.norm(), b = (r + d).norm();
  return -(2.0 * r.dot(d) + d.squaredNorm()) / (a * b * (a + b));
}

// Relative to the reference orbit (primes): momentum P', kinetic energy K' and angular momentum
// H' (about the reference point) of link k's velocities minus v_ref.
struct RelativeMotion {
  Vec3 momentum, angular_momentum;
  double kinetic = 0.0;
};

// A link's potential in the point mass's field [J]: in all, V; split as V = -mu m / |r_ref| +
// point_deviation + moments, the point part relative to the reference point's exactly.
struct GravityTerms {
  double potential = 0.0, point_deviation = 0.0, moments = 0.0;
};

// The field's expansion about the origin D in the link's moments (T 9), as its forces take it.
GravityTerms momentGravity(double mu, const LinkCache& c, const Vec3& r_ref) {
  GravityTerms g;
  g.potential = detail::bodyGravity(mu, c.m, c.S_B, c.Pi_B, c.T, c.D).potential;
  g.moments = detail::gravityMomentPotential(mu, c.S_B, c.Pi_B, c.T.transpose() * c.D);
  g.point_deviation = -mu * c.m * inverseDistanceChange(r_ref, c.D_rel);
  return g;
}

// The link kinds' parts of the invariants (compile/link_kind.hpp): a link's motion relative to
// the reference orbit, its potential in the point mass's field, and its internal energies.
template <LinkKind>
struct InvariantKind;

template <>
struct InvariantKind<LinkKind::kRigid> {
  static RelativeMotion relativeMotion(const LinkModel&, const LinkCache& c) {
    RelativeMotion r;
    const Mat3& T = c.T;
    const Vec3 v_B = T.transpose() * c.Ddot_rel;
    const Vec3& w = c.omega_B;
    r.kinetic =
        0.5 * c.m * c.Ddot_rel.squaredNorm() + v_B.dot(w.cross(c.S_B)) + 0.5 * w.dot(c.J_B * w);
    r.momentum = c.m * c.Ddot_rel + T * w.cross(c.S_B);
    r.angular_momentum = c.D_rel.cross(r.momentum) + T * (c.S_B.cross(v_B) + c.J_B * w);
    return r;
  }
  static GravityTerms gravity(double mu, const LinkModel&, const LinkCache& c, const Vec3& r_ref) {
    return momentGravity(mu, c, r_ref);
  }
  // (a rigid body stores no strain energy and dissipates nothing)
  static void addInternalEnergies(const LinkModel&, const LinkCache&, Invariants&) {}
};

template <>
struct InvariantKind<LinkKind::kTether> {
  static RelativeMotion relativeMotion(const LinkModel& lm, const LinkCache& c) {
    RelativeMotion r;
    const Mat3& T = c.T;
    const TetherCache& tc = c.tether;
    const ModalIntegrals& mi = lm.tether.modal();
    // Material velocity in the tether frame: T^T Ddot' + omega x g + gdot.
    Mat3X Cv = skew(c.omega_B) * tc.Cg + tc.Cgd;
    Cv.col(ModalIntegrals::kOne) += T.transpose() * c.Ddot_rel;
    MatX3 GCvT(mi.nb, 3);
    detail::gramProduct(mi.gram, Cv, GCvT);
    r.kinetic = 0.5 * c.m * detail::fieldOuter(Cv, GCvT).trace();
    r.momentum = c.m * (T * (Cv * mi.mean));
    const Vec3 gxv = detail::crossOfOuter(detail::fieldOuter(tc.Cg, GCvT));  // int g x v
    r.angular_momentum = c.D_rel.cross(r.momentum) + T * (c.m * gxv);
    return r;
  }
  static GravityTerms gravity(double mu, const LinkModel&, const LinkCache& c, const Vec3& r_ref) {
    return momentGravity(mu, c, r_ref);
  }
  // The strain energy (eq. 19) and the Rayleigh function W (eq. 20).
  static void addInternalEnergies(const LinkModel& lm, const LinkCache& c, Invariants& inv) {
    inv.strain += detail::tetherStrainEnergy(lm.tether, c.tether);
    inv.dissipation += detail::tetherDissipation(lm.tether, c.tether);
  }
};

// A bead tether (theory.md 15): sums over its points, the exit (j = 0, at D with Ddot) and the
// beads (D + s_j, Ddot + w_j).
template <>
struct InvariantKind<LinkKind::kBeads> {
  template <class Visit>
  static void forPoints(const LinkModel& lm, const LinkCache& c, Visit&& visit) {
    const detail::BeadCache& bc = c.beads;
    const int n = lm.tether.beads;
    visit(bc.masses.of(0, n), c.D_rel, c.Ddot_rel);
    for (int j = 0; j < n; ++j)
      visit(bc.masses.of(j + 1, n), Vec3(c.D_rel + bc.offset.col(j)),
            Vec3(c.Ddot_rel + bc.rel_velocity.col(j)));
  }
  static RelativeMotion relativeMotion(const LinkModel& lm, const LinkCache& c) {
    RelativeMotion r;
    r.momentum.setZero();
    r.angular_momentum.setZero();
    forPoints(lm, c, [&](double m, const Vec3& x, const Vec3& v) {
      r.kinetic += 0.5 * m * v.squaredNorm();
      r.momentum += m * v;
      r.angular_momentum += m * x.cross(v);
    });
    return r;
  }
  // Each point in the field itself (its force is the field at the point: T 94).
  static GravityTerms gravity(double mu, const LinkModel& lm, const LinkCache& c,
                              const Vec3& r_ref) {
    GravityTerms g;
    forPoints(lm, c, [&](double m, const Vec3& x, const Vec3&) {
      g.potential -= mu * m / (r_ref + x).norm();
      g.point_deviation -= mu * m * inverseDistanceChange(r_ref, x);
    });
    return g;
  }
  static void addInternalEnergies(const LinkModel& lm, const LinkCache& c, Invariants& inv) {
    inv.strain += detail::beadStrainEnergy(lm.tether, c.beads.l, c.beads.segments);
    inv.dissipation += detail::beadDissipation(lm.tether, c.beads.l, c.beads.segments);
  }
};

}  // namespace

namespace {

// The invariants of links [first, end), without the reference orbit's offsets.
Invariants linkRangeInvariants(const Model& model, const Workspace& ws, int first, int end) {
  Invariants inv;
  const double mu = model.orbit.mu();
  const Vec3& r_ref = ws.data().orbit_state.r;
  const Vec3& v_ref = ws.data().orbit_state.v;
  Vec3 first_moment_rel = Vec3::Zero(), momentum_rel = Vec3::Zero();
  double kinetic_rel_ref = 0.0;  // kinetic energy of the velocities relative to v_ref
  for (int k = first; k < end; ++k) {
    const LinkModel& lm = model.links[k];
    const LinkCache& c = ws.data().links[k];
    const Mat3& T = c.T;
    const RelativeMotion rel = detail::forKind<InvariantKind>(
        lm.kind, [&](auto kind) { return kind.relativeMotion(lm, c); });
    const Vec3 &Pp = rel.momentum, &Hp = rel.angular_momentum;
    const double Kp = rel.kinetic;
    detail::forKind<InvariantKind>(lm.kind,
                                   [&](auto kind) { kind.addInternalEnergies(lm, c, inv); });
    const Vec3 Sp = c.m * c.D_rel + T * c.S_B;  // first moment about the reference point
    const GravityTerms g = detail::forKind<InvariantKind>(
        lm.kind, [&](auto kind) { return kind.gravity(mu, lm, c, r_ref); });
    const double V = g.potential, V_moments = g.moments, V_point_dev = g.point_deviation;
    inv.gravity += V + c.environment.potential;  // (the zonal harmonics, T 33)
    inv.kinetic += 0.5 * c.m * v_ref.squaredNorm() + v_ref.dot(Pp) + Kp;
    inv.energy_deviation += v_ref.dot(Pp) + Kp + V_point_dev + V_moments + c.environment.potential;
    kinetic_rel_ref += Kp;
    inv.angular_momentum_deviation += r_ref.cross(Pp) + Sp.cross(v_ref) + Hp;
    inv.mass += c.m;
    first_moment_rel += Sp;
    momentum_rel += Pp;
  }
  inv.energy_deviation += inv.strain;
  inv.angular_momentum = inv.mass * r_ref.cross(v_ref) + inv.angular_momentum_deviation;
  inv.momentum = inv.mass * v_ref + momentum_rel;
  inv.r_cm = r_ref + first_moment_rel / inv.mass;
  inv.v_cm = v_ref + momentum_rel / inv.mass;
  // Motion relative to the centre of mass, from the deviations (no 1e12-sized differences):
  // E_rel = E - (M v_cm^2 / 2 - mu M / r_cm), H_rel = H - M r_cm x v_cm.
  const Vec3 dr = first_moment_rel / inv.mass, dv = momentum_rel / inv.mass;
  inv.r_cm_rel = dr;
  const double M = inv.mass;
  inv.energy_relative = inv.energy_deviation - (M * v_ref.dot(dv) + 0.5 * M * dv.squaredNorm() -
                                                mu * M * inverseDistanceChange(r_ref, dr));
  // The centre of mass's orbital energy holds its zonal potential too: 1.5e4 J/kg, where a lone
  // body's relative energy is 1e-7 J/kg (T 33).
  if (model.environment.hasZonal())
    inv.energy_relative -= M * detail::zonalField(model.environment, inv.r_cm).potential;
  inv.kinetic_relative = kinetic_rel_ref - 0.5 * momentum_rel.squaredNorm() / M;
  inv.angular_momentum_relative =
      inv.angular_momentum_deviation - M * (r_ref.cross(dv) + dr.cross(v_ref) + dr.cross(dv));
  return inv;
}

}  // namespace

Invariants computeInvariants(const Model& model, const Workspace& ws) {
  Invariants inv = linkRangeInvariants(model, ws, 0, model.numLinks());
  // After a re-basing the deviations still count from the original reference orbit (T 47).
  inv.energy_deviation += ws.data().reference_energy_offset;
  inv.angular_momentum_deviation += ws.data().reference_angular_momentum_offset;
  return inv;
}

Invariants partInvariants(const Model& model, const Workspace& ws, int root) {
  Invariants inv = linkRangeInvariants(model, ws, root, model.partEnd(root));
  // The offsets are M (eps_ref - eps_ref(0)) and M (h_ref - h_ref(0)) (T 47): a part's share is
  // its share of the mass, so that the parts' deviations add up to the whole's.
  double mass = 0.0;
  for (const LinkCache& c : ws.data().links) mass += c.m;
  inv.energy_deviation += inv.mass / mass * ws.data().reference_energy_offset;
  inv.angular_momentum_deviation += inv.mass / mass * ws.data().reference_angular_momentum_offset;
  return inv;
}

EnergyCheck energyCheck(const Model& model) {
  // A pinned first link follows the Kepler orbit: its constraint does work if the orbit is
  // elliptic or the field is not the point mass's.
  if (model.pinned() && (model.orbit.eccentricity() > 0.0 || model.environment.hasForces()))
    return EnergyCheck::kNone;
  // Drag, the Lorentz force, reels, offset drives, a body's actuators or damping work.
  bool work = model.environment.hasAtmosphere();
  for (const LinkModel& l : model.links) {
    if (l.isTether() && l.tether.carriesCurrent()) work = true;
    if (!l.attachment.isConstant() || l.controlledOffset() || l.actuatedBody()) work = true;
    if (l.isTether() &&
        (!l.tether.length.isConstant() || l.tether.controlledReel() || l.tether.damping > 0.0))
      work = true;
  }
  if (model.pinned()) return work ? EnergyCheck::kJacobiBalance : EnergyCheck::kJacobi;
  return work ? EnergyCheck::kEnergyBalance : EnergyCheck::kEnergy;
}

AngularMomentumCheck angularMomentumCheck(const Model& model) {
  if (model.pinned()) return AngularMomentumCheck::kNone;
  for (const LinkModel& l : model.links)  // (thrusters and attitude holds: external, 5.8)
    if (l.actuatedBody()) return AngularMomentumCheck::kNone;
  for (const LinkModel& l : model.links)
    if (l.feelsDragOrLorentz(model.environment)) return AngularMomentumCheck::kNone;
  return model.environment.hasZonal() ? AngularMomentumCheck::kAxial : AngularMomentumCheck::kFull;
}

const char* describe(AngularMomentumCheck check) {
  switch (check) {
    case AngularMomentumCheck::kFull:
      return "angular momentum about Earth's centre (conserved: free first link, point-mass "
             "gravity, no drag or Lorentz force)";
    case AngularMomentumCheck::kAxial:
      return "angular momentum about Earth's axis, H . pole (conserved: free first link, the "
             "zonal harmonics' field is axisymmetric; its torque turns the rest of H)";
    case AngularMomentumCheck::kNone:
      return "none applies: the first link is pinned (its orbit exerts a torque about Earth's "
             "centre), or drag, the Lorentz force, thrusters or an attitude hold exert one";
  }
  return "";
}

const char* describe(EnergyCheck check) {
  switch (check) {
    case EnergyCheck::kEnergy:
      return "total energy (conserved: free first link, nothing prescribed moves, no damping)";
    case EnergyCheck::kJacobi:
      return "Jacobi integral E - n H_z (conserved: first link pinned to a circular orbit)";
    case EnergyCheck::kEnergyBalance:
      return "energy balance E(t) - E(0) - int (P - 2 W) dt, the work of reels, offset drives, "
             "drag, the Lorentz force and damping integrated by the trapezoid rule over the output "
             "rows (so limited "
             "by the output interval)";
    case EnergyCheck::kJacobiBalance:
      return "balance of the Jacobi integral (E - n H_z)(t) - (E - n H_z)(0) - int (P - 2 W) dt, "
             "the work of reels, offset drives and damping integrated by the trapezoid rule over "
             "the output rows (so limited by the output interval)";
    case EnergyCheck::kNone:
      return "none applies: the first link is pinned to the Kepler orbit, and its constraint does "
             "work on the system (the orbit is elliptic, or the environment's forces act)";
  }
  return "";
}

}  // namespace tethys
