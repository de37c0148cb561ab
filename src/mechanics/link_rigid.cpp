// Rigid link: eqs. (13)-(14) specialised to a rigid body, with quasi-velocities.
// Velocity v = (Ddot [P], omega [body]); K = 1/2 m |Ddot|^2 + Ddot.T(omega x S) + 1/2 omega.J omega
// with S and J about the frame origin (the joint). See docs/theory.md, section "Rigid links".
#include <cassert>
#include <cmath>

#include "mechanics/gravity.hpp"
#include "mechanics/links.hpp"

namespace tethys::detail {

void rigidMassProperties(const RigidModel& rm, const TetherModel* deployed,
                         const ProfileSample& deployed_length, MassProperties& c) {
  c.m = rm.mass;
  c.S_B = rm.first_moment_B;
  c.J_B = rm.inertia_origin_B;
  c.mdot = 0.0;
  c.Sdot_B.setZero();
  c.Jdot_B.setZero();
  if (deployed) {
    // The stowed tether is a point mass at the deployer: m(t) = m(0) - rho (l(t) - l(0)).
    const double dm = -deployed->density * (deployed_length.value - deployed->length0);
    const double dmdot = -deployed->density * deployed_length.rate;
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

void rigidLinkTerms(double mu, const LinkKinematics& kin, const LinkLoads& loads, LinkTerms& out) {
  const Mat3& T = kin.T;
  const Vec3& w = kin.omega_B;
  // A rigid link's velocity has 6 entries: views of fixed size on the terms' storage.
  assert(out.M.rows() == 6 && out.M.cols() == 6 && out.h.size() == 6 && out.B.cols() == 6);
  Eigen::Map<Eigen::Matrix<double, 6, 6>> M(out.M.data());
  Eigen::Map<Eigen::Matrix<double, 6, 1>> h(out.h.data());
  Eigen::Map<Eigen::Matrix<double, 3, 6>> B(out.B.data());
  // Mass matrix.
  M.topLeftCorner<3, 3>() = kin.m * Mat3::Identity();
  const Mat3 TSx = T * skew(kin.S_B);
  M.block<3, 3>(0, 3) = -TSx;
  M.block<3, 3>(3, 0) = -TSx.transpose();
  M.block<3, 3>(3, 3) = kin.J_B;
  // Gravity, eq. (17) (T 9): force on the origin (P) and torque about it (body axes).
  const BodyGravity g = bodyGravity(mu, kin.m, kin.S_B, kin.Pi_B, T, kin.D);
  const Vec3& Fg = g.force;
  // Generalized forces minus velocity terms (Lagrange with time-varying m, S, J).
  const Vec3 v_B = T.transpose() * kin.Ddot;
  h.head<3>() = Fg + loads.force - T * (w.cross(w.cross(kin.S_B)) + w.cross(kin.Sdot_B)) -
                kin.mdot * kin.Ddot;
  h.segment<3>(3) = g.torque_B + loads.torque_B + loads.point_B.cross(T.transpose() * loads.force) -
                    w.cross(kin.J_B * w) - kin.Jdot_B * w - kin.Sdot_B.cross(v_B);
  // Next joint: velocity of the attachment point = Ddot + T (omega x p) + T pdot.
  B.leftCols<3>().setIdentity();
  B.rightCols<3>() = -T * skew(kin.p_B);
}

}  // namespace tethys::detail
