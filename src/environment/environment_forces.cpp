// The environment's forces on the links (docs/theory.md 11.3, 11.4): on a rigid body at its
// centre of mass; along a tether by Gauss quadrature over the environment nodes, projected on
// every coordinate through dR/dv (T 35), and on its length through dR/dl at a material point
// (T 36). Per node: the zonal gravity and the drag of the co-rotating atmosphere.
#include "environment_forces.hpp"

#include <cmath>

#include "../mechanics/gravity.hpp"
#include "../mechanics/links.hpp"

namespace tethys::detail {

namespace {

// The co-rotating atmosphere at r (P axes): its density [kg/m^3] and its velocity [m/s].
struct Air {
  double density = 0.0;
  Vec3 velocity = Vec3::Zero();
};
Air airAt(const EnvironmentModel& env, const EnvironmentInstant& now, const Vec3& r) {
  Air air;
  const double rn = r.norm();
  const double s = r.dot(env.pole_P) / rn;  // sine of the geocentric latitude
  // Height over the ellipsoid along the radius, r - b / sqrt(1 - e^2 cos^2(lat)) (T 37: within
  // 2 m of the geodetic height below 1000 km).
  const double f = kWgs84Flattening, e2 = f * (2.0 - f), b = kEarthRadius * (1.0 - f);
  const double height = rn - b / std::sqrt(1.0 - e2 * (1.0 - s * s));
  const double cos2_half_psi = 0.5 + 0.5 * r.dot(now.bulge_apex_P) / rn;
  air.density = atmosphereDensity(env.atmosphere, height, cos2_half_psi);
  if (env.atmosphere.corotating) air.velocity = kEarthRotationRate * env.pole_P.cross(r);
  return air;
}

}  // namespace

LinkEnvironment rigidEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                 const RigidModel& rm, const LinkKinematics& kin, LinkTerms& out) {
  LinkEnvironment e;
  const Vec3 c_B = kin.S_B / kin.m;  // centre of mass, body axes
  const Vec3 c_P = kin.D + kin.T * c_B;
  const ZonalField zonal = zonalField(env, c_P);
  Vec3 force = kin.m * zonal.acceleration;
  e.potential = kin.m * zonal.potential;
  if (rm.drag_area_cd > 0.0 && env.hasAtmosphere()) {  // T 39
    const Air air = airAt(env, now, c_P);
    const Vec3 v = kin.Ddot + kin.T * kin.omega_B.cross(c_B);
    const Vec3 v_rel = v - air.velocity;
    const Vec3 drag = -0.5 * air.density * rm.drag_area_cd * v_rel.norm() * v_rel;
    e.power += drag.dot(v);
    force += drag;
  }
  out.h.head<3>() += force;
  out.h.segment<3>(3) += c_B.cross(kin.T.transpose() * force);
  // The stowed tether leaves at the stow point p: with V = m phi(c), c = S / m, and dm = -dS/p,
  // dV/dm = phi(c) + grad phi(c) . (p - c) (T 36).
  if (rm.deploys_tether >= 0)
    e.stow_potential = zonal.potential - zonal.acceleration.dot(kin.T * (rm.stow_point_B - c_B));
  return e;
}

LinkEnvironment tetherEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                  const TetherModel& tm, const LinkKinematics& kin,
                                  const TetherCache& tc, LinkTerms& out) {
  LinkEnvironment e;
  const ModalIntegrals& mi = tm.modal();
  const Mat3& T = kin.T;
  const double l = tc.l, rho = tm.density;
  const double* delta = tc.delta.data();
  const bool drag = tm.drag_diameter_cd > 0.0 && env.hasAtmosphere();
  Vec3 force = Vec3::Zero(), moment_B = Vec3::Zero();  // int f dx [P], int g x f dx [body]
  double length_projection = 0.0;                      // Q_l = int f . T s dx
  double* modal = out.h.data() + kTetherModalVelocity;
  for (int q = 0; q < mi.numEnvironmentNodes(); ++q) {
    const double xi = mi.env_xi[q], wl = mi.env_weight[q] * l;
    // g = l xi i + Phi delta and the slope Phi' delta at the node (T 4, eq. 8).
    Vec3 g(l * xi, 0.0, 0.0), slope = Vec3::Zero();
    for (int j = 0; j < mi.nx; ++j) {
      g.x() += mi.env_u(q, j) * delta[mi.modeX(j)];
      slope.x() += mi.env_ud(q, j) * delta[mi.modeX(j)];
    }
    for (int j = 0; j < mi.ny; ++j) {
      g.y() += mi.env_v(q, j) * delta[mi.modeY(j)];
      slope.y() += mi.env_vd(q, j) * delta[mi.modeY(j)];
    }
    for (int j = 0; j < mi.nz; ++j) {
      g.z() += mi.env_v(q, j) * delta[mi.modeZ(j)];
      slope.z() += mi.env_vd(q, j) * delta[mi.modeZ(j)];
    }
    const Vec3 s = Vec3::UnitX() + ((1.0 - xi) / l) * slope;  // dR/dl at the material point
    const Vec3 R = kin.D + T * g;
    // The force per unit length there [N/m]: the zonal harmonics' gravity, and the drag.
    const ZonalField zonal = zonalField(env, R);
    Vec3 f_P = rho * zonal.acceleration;
    e.potential += wl * rho * zonal.potential;
    if (drag) {  // T 40: the normal component of the relative wind on a cylinder
      const Air air = airAt(env, now, R);
      const Vec3 gdot = tc.Cgd * mi.env_basis.row(q).transpose();
      const Vec3 Rdot = kin.Ddot + T * (kin.omega_B.cross(g) + gdot);
      const Vec3 tangent = (T * (Vec3::UnitX() + slope / l)).normalized();
      const Vec3 v_rel = Rdot - air.velocity;
      const Vec3 v_normal = v_rel - v_rel.dot(tangent) * tangent;
      const Vec3 f_drag = -0.5 * air.density * tm.drag_diameter_cd * v_normal.norm() * v_normal;
      e.power += wl * f_drag.dot(Rdot);
      f_P += f_drag;
    }
    const Vec3 f_B = T.transpose() * f_P;
    force += wl * f_P;
    moment_B += wl * g.cross(f_B);
    length_projection += wl * f_B.dot(s);
    for (int j = 0; j < mi.nx; ++j) modal[mi.modeX(j)] += wl * mi.env_u(q, j) * f_B.x();
    for (int j = 0; j < mi.ny; ++j) modal[mi.modeY(j)] += wl * mi.env_v(q, j) * f_B.y();
    for (int j = 0; j < mi.nz; ++j) modal[mi.modeZ(j)] += wl * mi.env_v(q, j) * f_B.z();
  }
  out.h.head<3>() += force;
  out.h.segment<2>(3) += tc.E.transpose() * moment_B;
  // f_l's share (T 36): dV_J/dl in the label form, rho phi_J at the root (where the material
  // enters) plus int rho grad phi_J . T s dx, and -Q_l of every force.
  e.length_force = rho * zonalField(env, kin.D).potential - length_projection;
  return e;
}

}  // namespace tethys::detail
