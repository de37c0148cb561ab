// Rigid link: eqs. (13)-(14) specialised to a rigid body, with quasi-velocities.
// Velocity v = (Ddot [P], omega [body]); K = 1/2 m |Ddot|^2 + Ddot.T(omega x S) + 1/2 omega.J omega
// with S and J about the frame origin (the joint). See docs/theory.md, section "Rigid links".
#include <cmath>

#include "gravity.hpp"
#include "links.hpp"

namespace tethys::detail {

void rigidMassProperties(const Model& model, int k, const Workspace& ws, LinkCache& c) {
  const RigidModel& rm = model.links[k].rigid;
  c.m = rm.mass;
  c.S_B = rm.first_moment_B;
  c.J_B = rm.inertia_origin_B;
  c.mdot = 0.0;
  c.Sdot_B.setZero();
  c.Jdot_B.setZero();
  if (rm.deploys_tether >= 0) {
    // The stowed tether is a point mass at the deployer: m(t) = m(0) - rho (l(t) - l(0)).
    const TetherModel& tm = model.links[rm.deploys_tether].tether;
    const ProfileSample ls = tm.length(ws.t, ws.side);
    const double dm = -tm.density * (ls.value - tm.length0), dmdot = -tm.density * ls.rate;
    const Vec3& p = rm.stow_point_B;
    const Mat3 Jp = p.squaredNorm() * Mat3::Identity() - p * p.transpose();
    c.m += dm;
    c.S_B += dm * p;
    c.J_B += dm * Jp;
    c.mdot = dmdot;
    c.Sdot_B = dmdot * p;
    c.Jdot_B = dmdot * Jp;
  }
  c.Pi_B = 0.5 * c.J_B.trace() * Mat3::Identity() - c.J_B;
}

void rigidLinkTerms(const Model& model, int k, LinkCache& c, const LinkLoads& loads) {
  const double mu = model.orbit.mu();
  const Mat3& T = c.T;
  const Vec3& w = c.omega_B;
  // Mass matrix.
  c.M.setZero();
  c.M.topLeftCorner<3, 3>() = c.m * Mat3::Identity();
  const Mat3 TSx = T * skew(c.S_B);
  c.M.block<3, 3>(0, 3) = -TSx;
  c.M.block<3, 3>(3, 0) = -TSx.transpose();
  c.M.block<3, 3>(3, 3) = c.J_B;
  // Gravity, eq. (17) (T 9): force on the origin (P) and torque about it (body axes).
  const BodyGravity g = bodyGravity(mu, c.m, c.S_B, c.Pi_B, T, c.D);
  const Vec3& Fg = g.force;
  // Generalized forces minus velocity terms (Lagrange with time-varying m, S, J).
  const Vec3 v_B = T.transpose() * c.Ddot;
  c.h.head<3>() =
      Fg + loads.force - T * (w.cross(w.cross(c.S_B)) + w.cross(c.Sdot_B)) - c.mdot * c.Ddot;
  c.h.segment<3>(3) = g.torque_B + loads.torque_B +
                      loads.point_B.cross(T.transpose() * loads.force) - w.cross(c.J_B * w) -
                      c.Jdot_B * w - c.Sdot_B.cross(v_B);
  // Next joint: velocity of the attachment point = Ddot + T (omega x p) + T pdot.
  c.B.leftCols<3>().setIdentity();
  c.B.rightCols<3>() = -T * skew(c.p_B);
}

}  // namespace tethys::detail
