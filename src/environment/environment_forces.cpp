// The environment's forces on the links (docs/theory.md 11.3): on a rigid body at its centre of
// mass; along a tether by Gauss quadrature over the environment nodes, projected on every
// coordinate through dR/dv (T 35), and on its length through dR/dl at a material point (T 36).
#include "environment_forces.hpp"

#include "../mechanics/gravity.hpp"
#include "../mechanics/links.hpp"

namespace tethys::detail {

LinkEnvironment rigidEnvironment(const EnvironmentModel& env, double t, const RigidModel& rm,
                                 const LinkKinematics& kin, LinkTerms& out) {
  LinkEnvironment e;
  const Vec3 c_B = kin.S_B / kin.m;  // centre of mass, body axes
  const ZonalField zonal = zonalField(env, kin.D + kin.T * c_B);
  const Vec3 force = kin.m * zonal.acceleration;
  out.h.head<3>() += force;
  out.h.segment<3>(3) += c_B.cross(kin.T.transpose() * force);
  e.potential = kin.m * zonal.potential;
  // The stowed tether leaves at the stow point p: with V = m phi(c), c = S / m, and dm = -dS/p,
  // dV/dm = phi(c) + grad phi(c) . (p - c) (T 36).
  if (rm.deploys_tether >= 0)
    e.stow_potential = zonal.potential - zonal.acceleration.dot(kin.T * (rm.stow_point_B - c_B));
  return e;
}

LinkEnvironment tetherEnvironment(const EnvironmentModel& env, double t, const TetherModel& tm,
                                  const LinkKinematics& kin, const TetherCache& tc,
                                  LinkTerms& out) {
  LinkEnvironment e;
  const ModalIntegrals& mi = tm.modal();
  const Mat3& T = kin.T;
  const double l = tc.l, rho = tm.density;
  const double* delta = tc.delta.data();
  Vec3 force = Vec3::Zero(), moment_B = Vec3::Zero();  // int f dx [P], int g x f dx [body]
  double length_projection = 0.0;                      // Q_l = int f . T s dx
  double* modal = out.h.data() + kTetherModalVelocity;
  for (int q = 0; q < mi.numEnvironmentNodes(); ++q) {
    const double xi = mi.env_xi[q], wl = mi.env_weight[q] * l, om = (1.0 - xi) / l;
    // g = l xi i + Phi delta and s = i + (1 - xi) Phi' delta / l at the node (T 4, eq. 8).
    Vec3 g(l * xi, 0.0, 0.0), s(1.0, 0.0, 0.0);
    for (int j = 0; j < mi.nx; ++j) {
      g.x() += mi.env_u(q, j) * delta[mi.modeX(j)];
      s.x() += om * mi.env_ud(q, j) * delta[mi.modeX(j)];
    }
    for (int j = 0; j < mi.ny; ++j) {
      g.y() += mi.env_v(q, j) * delta[mi.modeY(j)];
      s.y() += om * mi.env_vd(q, j) * delta[mi.modeY(j)];
    }
    for (int j = 0; j < mi.nz; ++j) {
      g.z() += mi.env_v(q, j) * delta[mi.modeZ(j)];
      s.z() += om * mi.env_vd(q, j) * delta[mi.modeZ(j)];
    }
    // The force per unit length there [N/m]: the zonal harmonics' gravity.
    const ZonalField zonal = zonalField(env, kin.D + T * g);
    const Vec3 f_P = rho * zonal.acceleration;
    e.potential += wl * rho * zonal.potential;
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
  // enters) plus int rho grad phi_J . T s dx = -Q_l of the zonal force.
  e.length_force = rho * zonalField(env, kin.D).potential - length_projection;
  return e;
}

}  // namespace tethys::detail
