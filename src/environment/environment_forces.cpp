// The environment's forces on the links (docs/theory.md 11.3, 11.4): on a rigid body at its
// centre of mass; along a tether by Gauss quadrature over the environment nodes, projected on
// every coordinate through dR/dv (T 35), and on its length through dR/dl at a material point
// (T 36). Per node: the zonal gravity, the drag of the co-rotating atmosphere and the Lorentz
// force on the tether's current.
#include "environment/environment_forces.hpp"

#include <algorithm>
#include <cmath>

#include "environment/bare_tether.hpp"
#include "mechanics/gravity.hpp"
#include "mechanics/links.hpp"
#include "tethys/limits.hpp"

namespace tethys::detail {

namespace {

// The co-rotating atmosphere at r: its density [kg/m^3] and its velocity [m/s], in the axes of r,
// of the Earth's pole and of the bulge's apex (P axes, or a body's), which ecef_from_axes turns
// into the Earth-fixed frame (NRLMSISE-00's place).
struct Air {
  double density = 0.0;
  Vec3 velocity = Vec3::Zero();
};
// [m] The height of r over the ellipsoid along the radius, r - b / sqrt(1 - e^2 cos^2(lat))
// (T 37: within 2 m of the geodetic height below 1000 km); pole in r's axes.
double heightAlongRadius(const Vec3& pole, const Vec3& r, double inv_r) {
  const double s = r.dot(pole) * inv_r;  // sine of the geocentric latitude
  const double f = kWgs84Flattening, e2 = f * (2.0 - f), b = kEarthRadius * (1.0 - f);
  return r.squaredNorm() * inv_r - b / std::sqrt(1.0 - e2 * (1.0 - s * s));
}
Air airAt(const EnvironmentModel& env, const EnvironmentInstant& now, const Vec3& pole,
          const Vec3& bulge_apex, const Mat3& ecef_from_axes, const Vec3& r, double inv_r) {
  Air air;
  if (env.atmosphere.corotating) air.velocity = kEarthRotationRate * pole.cross(r);
  if (env.atmosphere.model == AtmosphereModel::kNrlmsise00) {
    air.density = nrlmsiseDensity(now, ecef_from_axes * r);
    return air;
  }
  const double height = heightAlongRadius(pole, r, inv_r);
  const double cos2_half_psi = 0.5 + 0.5 * r.dot(bulge_apex) * inv_r;
  air.density = atmosphereDensity(env.atmosphere, height, cos2_half_psi);
  return air;
}

// The distributed forces, one function each: the force at a point (per unit length along a
// tether, whole at a body's centre of mass) and what the invariants count of it, its potential
// (a conservative force) or its power (one that is not). Every kind of link composes them at its
// points: a body at its centre of mass, a tether at the environment nodes.
struct ForceDensity {
  Vec3 force = Vec3::Zero();  // [N/m] or [N]
  double potential = 0.0;     // [J/m] or [J]
  double power = 0.0;         // [W/m] or [W]
};

// The zonal harmonics' gravity (T 33) per unit mass at r (r's axes; the pole in the same axes):
// a link multiplies it by its mass, a tether by its density.
ForceDensity zonalGravity(const EnvironmentModel& env, const Vec3& pole, const Vec3& r,
                          double inv_r) {
  const ZonalField zonal = zonalField(env, pole, r, inv_r);
  return {zonal.acceleration, zonal.potential, 0.0};
}

// Drag in the co-rotating atmosphere (T 39, T 40) of a point moving at v: on a body (no tangent)
// the whole relative wind, on a tether the component normal to its tangent dR/dx (a cylinder).
// cd_size: Cd A [m^2] of a body, Cd d [m] of a tether.
ForceDensity drag(const Air& air, const Vec3& v, const Vec3* tangent, double cd_size) {
  Vec3 v_rel = v - air.velocity;
  if (tangent) v_rel -= (v_rel.dot(*tangent) / tangent->squaredNorm()) * *tangent;
  ForceDensity d;
  d.force = -0.5 * air.density * cd_size * v_rel.norm() * v_rel;
  d.power = d.force.dot(v);
  return d;
}

// The Lorentz force on a current along the tangent dR/dx in the field B (T 44), per ampere: its
// force dR/dx x B [N/(A m)] and its power at the velocity Rdot; and the EMF density
// (Rdot - v_plasma) x B . dR/dx [V/m] of the wind through the co-rotating plasma (T 45).
struct LorentzDensity {
  Vec3 force_per_ampere;
  double power_per_ampere;
};
LorentzDensity lorentzPerAmpere(const Vec3& B, const Vec3& tangent, const Vec3& Rdot) {
  const Vec3 u = tangent.cross(B);
  return {u, u.dot(Rdot)};
}
double emfDensity(const Vec3& B, const Vec3& tangent, const Vec3& Rdot, const Vec3& v_plasma) {
  return (Rdot - v_plasma).cross(B).dot(tangent);
}

// The generalized forces of a force per unit length f (body axes) sampled at the environment
// nodes (T 35): on Ddot int f dx (body axes here, turned to P once), the moment int g x f dx for
// the angles, Q_l = int f . s dx on the length, and the modal forces int Phi^T f dx.
struct Projection {
  Vec3 force_B = Vec3::Zero(), moment_B = Vec3::Zero();
  double length = 0.0;
  double modal[3 * limits::kMaxModes] = {};
  void add(const ModalIntegrals& mi, int q, double wl, const Vec3& f_B, const Vec3& g,
           const Vec3& s) {
    force_B += wl * f_B;
    moment_B += wl * g.cross(f_B);
    length += wl * f_B.dot(s);
    for (int j = 0; j < mi.nx; ++j) modal[mi.modeX(j)] += wl * mi.env_u(q, j) * f_B.x();
    for (int j = 0; j < mi.ny; ++j) modal[mi.modeY(j)] += wl * mi.env_v(q, j) * f_B.y();
    for (int j = 0; j < mi.nz; ++j) modal[mi.modeZ(j)] += wl * mi.env_v(q, j) * f_B.z();
  }
  void addScaled(const Projection& p, double scale, int nf) {
    force_B += scale * p.force_B;
    moment_B += scale * p.moment_B;
    length += scale * p.length;
    for (int i = 0; i < nf; ++i) modal[i] += scale * p.modal[i];
  }
};

// The ohmic law's current [A] (T 46): EMF / R, clipped.
double ohmicCurrent(const TetherCurrentSpec& spec, double emf) {
  const double I = emf / spec.resistance;
  return spec.max_current > 0.0 ? std::clamp(I, -spec.max_current, spec.max_current) : I;
}

}  // namespace

LinkEnvironment rigidEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                 const RigidModel& rm, const LinkKinematics& kin, LinkTerms& out) {
  LinkEnvironment e;
  const Vec3 c_B = kin.S_B / kin.m;  // centre of mass, body axes
  const Vec3 c_P = kin.D + kin.T * c_B;
  const double inv_r = 1.0 / c_P.norm();
  const ForceDensity zonal = zonalGravity(env, env.pole_P, c_P, inv_r);  // per unit mass
  Vec3 force = kin.m * zonal.force;
  e.potential = kin.m * zonal.potential;
  if (rm.drag_area_cd > 0.0 && env.hasAtmosphere()) {
    const Air air = airAt(env, now, env.pole_P, now.bulge_apex_P, now.ecef_from_P, c_P, inv_r);
    const Vec3 v = kin.Ddot + kin.T * kin.omega_B.cross(c_B);
    const ForceDensity d = drag(air, v, nullptr, rm.drag_area_cd);
    e.power += d.power;
    force += d.force;
  }
  out.h.head<3>() += force;
  out.h.segment<3>(3) += c_B.cross(kin.T.transpose() * force);
  e.force = force;
  // The stowed tether leaves at the stow point p: with V = m phi(c), c = S / m, and dm = -dS/p,
  // dV/dm = phi(c) + grad phi(c) . (p - c) (T 36).
  if (rm.deploys_tether >= 0)
    e.stow_potential = zonal.potential - zonal.force.dot(kin.T * (rm.stow_point_B - c_B));
  return e;
}

LinkEnvironment beadEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                const TetherModel& tm, const LinkKinematics& kin,
                                const BeadCache& bc, LinkTerms& out) {
  LinkEnvironment e;
  const int n = tm.beads;
  // Point j (0 the exit), from the Earth's centre, and its velocity (P axes).
  auto point = [&](int j) { return j == 0 ? kin.D : Vec3(kin.D + bc.offset.col(j - 1)); };
  auto velocity = [&](int j) {
    return j == 0 ? kin.Ddot : Vec3(kin.Ddot + bc.rel_velocity.col(j - 1));
  };
  if (env.hasZonal())
    for (int j = 0; j <= n; ++j) {
      const Vec3 r = point(j);
      const ForceDensity zonal = zonalGravity(env, env.pole_P, r, 1.0 / r.norm());
      const double m = bc.masses.of(j, n);
      out.h.segment<3>(3 * j) += m * zonal.force;
      e.potential += m * zonal.potential;
      e.force += m * zonal.force;
    }
  if (tm.drag_diameter_cd > 0.0 && env.hasAtmosphere())
    for (int j = 0; j < n; ++j) {  // segment j + 1: points j and j + 1
      const Vec3 r = 0.5 * (point(j) + point(j + 1)), v = 0.5 * (velocity(j) + velocity(j + 1));
      const Vec3 tangent = point(j + 1) - point(j);
      const Air air =
          airAt(env, now, env.pole_P, now.bulge_apex_P, now.ecef_from_P, r, 1.0 / r.norm());
      const ForceDensity d = tangent.squaredNorm() > 0.0
                                 ? drag(air, v, &tangent, tm.drag_diameter_cd)
                                 : ForceDensity{};
      const Vec3 force = bc.masses.segment_length * d.force;  // [N] on the segment
      out.h.segment<3>(3 * j) += 0.5 * force;
      out.h.segment<3>(3 * j + 3) += 0.5 * force;
      e.power += force.dot(v);  // (= the halves' power at the two points' velocities)
      e.force += force;
    }
  return e;
}

namespace {

// Tether node q (TetherNode) into `node`, with its velocity if `moving`; inv_l = 1 / l.
template <bool kMoving>
void tetherNode(const ModalIntegrals& mi, int q, const TetherCache& tc, double inv_l,
                const Vec3& D_B, const Vec3& Ddot_B, const Vec3& omega_B, TetherNode& node) {
  const double xi = mi.env_xi[q], l = tc.l;
  const double* delta = tc.delta.data();
  node.g = Vec3(l * xi, 0.0, 0.0);
  node.slope = Vec3::Zero();
  for (int j = 0; j < mi.nx; ++j) {
    node.g.x() += mi.env_u(q, j) * delta[mi.modeX(j)];
    node.slope.x() += mi.env_ud(q, j) * delta[mi.modeX(j)];
  }
  for (int j = 0; j < mi.ny; ++j) {
    node.g.y() += mi.env_v(q, j) * delta[mi.modeY(j)];
    node.slope.y() += mi.env_vd(q, j) * delta[mi.modeY(j)];
  }
  for (int j = 0; j < mi.nz; ++j) {
    node.g.z() += mi.env_v(q, j) * delta[mi.modeZ(j)];
    node.slope.z() += mi.env_vd(q, j) * delta[mi.modeZ(j)];
  }
  node.s = Vec3::UnitX() + ((1.0 - xi) * inv_l) * node.slope;
  node.R = D_B + node.g;
  if constexpr (kMoving) {
    Vec3 gdot = Vec3::Zero();  // gdot = Cgd basis(x_q) (a loop: nb is a handful)
    for (int b = 0; b < mi.nb; ++b) gdot += mi.env_basis(q, b) * tc.Cgd.col(b);
    node.Rdot = Ddot_B + omega_B.cross(node.g) + gdot;
    node.dRdx = Vec3::UnitX() + inv_l * node.slope;
  } else {
    node.Rdot.setZero();
    node.dRdx.setZero();
  }
}

}  // namespace

void tetherField(const EnvironmentModel& env, const EnvironmentInstant& now, const TetherModel& tm,
                 const LinkKinematics& kin, const TetherCache& tc, TetherField& out) {
  out.emf = 0.0;
  const ModalIntegrals& mi = tm.modal();
  const double inv_l = 1.0 / tc.l;
  const Mat3& T = kin.T;
  const Vec3 D_B = T.transpose() * kin.D, Ddot_B = T.transpose() * kin.Ddot;
  const Vec3 pole_B = T.transpose() * env.pole_P;
  const bool dipole = env.magnetic.degree == 1;
  const Vec3 dipole_B = dipole ? Vec3(T.transpose() * now.dipole_P) : Vec3::Zero();
  const Mat3 ecef_from_B = dipole ? Mat3::Identity() : Mat3(now.ecef_from_P * T);
  Vec3 sum_B = Vec3::Zero();  // [T m] int B dx, body axes
  for (int q = 0; q < mi.numEnvironmentNodes(); ++q) {
    const double wl = mi.env_weight[q] * tc.l;
    TetherNode& node = out.nodes[q];
    tetherNode<true>(mi, q, tc, inv_l, D_B, Ddot_B, kin.omega_B, node);
    const double inv_r = 1.0 / node.R.norm();
    // (the field of degree 1 in closed form)
    const Vec3 B =
        dipole
            ? dipoleFieldAt(dipole_B, env.magnetic.radius, node.R, inv_r)
            : Vec3(ecef_from_B.transpose() * magneticFieldAt(env.magnetic, ecef_from_B * node.R));
    out.node_B[q] = B;
    const Vec3 v_plasma = kEarthRotationRate * pole_B.cross(node.R);
    out.emf += wl * emfDensity(B, node.dRdx, node.Rdot, v_plasma);
    sum_B += wl * B;
  }
  out.mean_B_P = T * (sum_B / tc.l);
}

namespace {

// A bare tether's current at the environment nodes (theory.md 11.9, T 87-T 90) in the plasma
// of its mean motional field EMF / l and its mean electron density over the nodes (at the height
// along the radius, T 37, and the Sun's zenith angle there).
BareTetherProfile bareTetherCurrent(const EnvironmentModel& env, const EnvironmentInstant& now,
                                    const TetherModel& tm, const Mat3& T, const TetherCache& tc,
                                    const TetherField& field,
                                    std::array<double, limits::kMaxEnvironmentNodes>& current) {
  const ModalIntegrals& mi = tm.modal();
  const Vec3 pole_B = T.transpose() * env.pole_P, sun_B = T.transpose() * now.sun_P;
  BareTetherPlasma plasma;
  plasma.length = tc.l;
  plasma.field = field.emf / tc.l;
  std::array<double, limits::kMaxEnvironmentNodes> x{};
  for (int q = 0; q < mi.numEnvironmentNodes(); ++q) {
    const Vec3& R = field.nodes[q].R;
    const double inv_r = 1.0 / R.norm();
    x[q] = mi.env_xi[q] * tc.l;
    plasma.density +=
        mi.env_weight[q] *
        electronDensity(env.ionosphere, heightAlongRadius(pole_B, R, inv_r), R.dot(sun_B) * inv_r);
  }
  return solveBareTether(tm.current.bare, plasma, mi.numEnvironmentNodes(), x.data(),
                         current.data());
}

}  // namespace

LinkEnvironment tetherEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                  const TetherModel& tm, const LinkKinematics& kin,
                                  const TetherCache& tc, const TetherField* field, LinkTerms& out) {
  LinkEnvironment e;
  const ModalIntegrals& mi = tm.modal();
  const Mat3& T = kin.T;
  const double l = tc.l, inv_l = 1.0 / l, rho = tm.density;
  const bool has_drag = tm.drag_diameter_cd > 0.0 && env.hasAtmosphere();
  const bool lorentz = field != nullptr;
  // A current known before the EMF (a profile's, a law's) joins the node's force; the ohmic law's
  // comes from the EMF, so its force is projected per ampere and scaled after the nodes; a bare
  // tether's varies along it, solved from the plasma at the nodes before them (T 87-T 90).
  const bool ohmic = lorentz && tm.current.law == CurrentLaw::kOhmic;
  const bool bare = lorentz && tm.current.law == CurrentLaw::kBare;
  BareTetherProfile profile;
  std::array<double, limits::kMaxEnvironmentNodes> bare_current{};  // [A] at the nodes
  if (bare) profile = bareTetherCurrent(env, now, tm, kin.T, tc, *field, bare_current);
  // (either law's cut back by a libration limit, T 83: tc.current_scale)
  const double current = lorentz && !ohmic ? tc.current_scale * tc.current_command : 0.0;  // [A]
  // Every node in the link's body axes: the fields are functions of the position and of a few
  // directions (the pole, the bulge's apex), which turn once per link; the magnetic field at the
  // nodes is the velocity pass's (tetherField).
  const Vec3 D_B = T.transpose() * kin.D, Ddot_B = T.transpose() * kin.Ddot;
  const Vec3 pole_B = T.transpose() * env.pole_P;
  const Vec3 apex_B = has_drag ? Vec3(T.transpose() * now.bulge_apex_P) : Vec3::Zero();
  const bool msis = has_drag && env.atmosphere.model == AtmosphereModel::kNrlmsise00;
  const Mat3 ecef_from_B = msis ? Mat3(now.ecef_from_P * T) : Mat3::Identity();
  Projection projected, per_ampere;     // every force; the ohmic Lorentz force at I = 1 A
  Vec3 lorentz_force_B = Vec3::Zero();  // [N] int I dR x B, body axes (ohmic: per ampere)
  double lorentz_power = 0.0;           // [W] (ohmic: per ampere)
  double mean_current = 0.0;            // [A] int I dx / l
  for (int q = 0; q < mi.numEnvironmentNodes(); ++q) {
    const double wl = mi.env_weight[q] * l;
    // (a current's field computed the node with its velocity already)
    TetherNode computed;
    if (!lorentz && has_drag)
      tetherNode<true>(mi, q, tc, inv_l, D_B, Ddot_B, kin.omega_B, computed);
    else if (!lorentz)
      tetherNode<false>(mi, q, tc, inv_l, D_B, Ddot_B, kin.omega_B, computed);
    const TetherNode& node = lorentz ? field->nodes[q] : computed;
    const double inv_r = 1.0 / node.R.norm();  // (the fields below share it)
    // The force per unit length there [N/m]: the zonal harmonics' gravity, and the drag.
    const ForceDensity zonal = zonalGravity(env, pole_B, node.R, inv_r);  // per unit mass
    Vec3 f = rho * zonal.force;
    e.potential += wl * rho * zonal.potential;
    if (has_drag) {
      const ForceDensity d = drag(airAt(env, now, pole_B, apex_B, ecef_from_B, node.R, inv_r),
                                  node.Rdot, &node.dRdx, tm.drag_diameter_cd);
      e.power += wl * d.power;
      f += d.force;
    }
    if (lorentz) {  // I dR x B (T 44)
      const LorentzDensity u = lorentzPerAmpere(field->node_B[q], node.dRdx, node.Rdot);
      const double I = ohmic ? 1.0 : bare ? tc.current_scale * bare_current[q] : current;
      lorentz_force_B += wl * I * u.force_per_ampere;
      lorentz_power += wl * I * u.power_per_ampere;
      mean_current += mi.env_weight[q] * I;
      if (ohmic)
        per_ampere.add(mi, q, wl, u.force_per_ampere, node.g, node.s);
      else
        f += I * u.force_per_ampere;
    }
    projected.add(mi, q, wl, f, node.g, node.s);
  }
  if (lorentz) {
    e.emf = field->emf;
    const double scale = ohmic ? tc.current_scale * ohmicCurrent(tm.current, e.emf) : 1.0;
    e.current = bare ? mean_current : ohmic ? scale : current;
    e.lorentz_power = scale * lorentz_power;
    e.lorentz_force = scale * (T * lorentz_force_B);
    e.power += e.lorentz_power;
    if (ohmic) projected.addScaled(per_ampere, scale, mi.nf());
    if (bare) {
      e.contactor_current = tc.current_scale * profile.contactor_current;
      e.bias_root = profile.bias_root;
      e.bias_tip = profile.bias_tip;
      e.saturated_length = profile.saturated_length;
    }
  }
  e.force = T * projected.force_B;
  out.h.head<3>() += e.force;
  out.h.segment<2>(3) += tc.E.transpose() * projected.moment_B;
  double* modal = out.h.data() + kTetherModalVelocity;
  for (int i = 0; i < mi.nf(); ++i) modal[i] += projected.modal[i];
  // f_l's share (T 36): dV_J/dl in the label form, rho phi_J at the root (where the material
  // enters) plus int rho grad phi_J . s dx, and -Q_l of every force.
  e.length_force = rho * zonalField(env, kin.D).potential - projected.length;
  return e;
}

}  // namespace tethys::detail
