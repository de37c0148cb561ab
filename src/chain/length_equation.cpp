// The l equation of a tether (docs/theory.md 4.3, T 15): the generalized force f_l that holds
// its length to the prescribed l(t), l treated as a coordinate with a multiplier, evaluated after
// the solve (the link's accelerations and the joint forces are known).
#include "../mechanics/gravity.hpp"
#include "../mechanics/links.hpp"
#include "tethys/outputs.hpp"
#include "workspace.hpp"

namespace tethys {

namespace {

// sum_rows int A_r B_r dxi for coefficient fields A, B (3 x nb).
double fieldDot(const ModalIntegrals& mi, const Mat3X& A, const Mat3X& B) {
  MatX3 GBt(mi.nb, 3);
  detail::gramProduct(mi.gram, B, GBt);
  return detail::fieldOuter(A, GBt).trace();
}

}  // namespace

double lengthForce(const Model& model, const Workspace& ws, int k) {
  const TetherModel& tm = model.links[k].tether;
  const ModalIntegrals& mi = tm.modal();
  const LinkCache& c = ws.links[k];
  const TetherCache& tc = c.tether;
  const int nx = mi.nx, ny = mi.ny, nz = mi.nz;
  // s0 = T (i + Phi'(0) delta / l) and Rdot(0) = Ddot + ldot s0, the velocity of the material
  // entering at the root.
  const Vec3 s0 = c.T * detail::endTangent(mi, tc, 0);
  const Vec3 Rdot0 = c.Ddot + tc.ldot * s0;
  // f_l = d/dt dK/dldot - dK/dl + dV/dl - Q_l.
  const double rho = tm.density, l = tc.l, ld = tc.ldot, m = c.m;
  const Mat3& T = c.T;
  // s(xi) = i + (1 - xi) Phi' delta / l: d R / d l at a fixed material point.
  Mat3X Cs;
  detail::materialLengthField(mi, tc, Cs);
  // Material acceleration (body frame) with the solved accelerations.
  const Vec3 Dddot_B = T.transpose() * c.vdot.head<3>();
  const Vec3 wdot = tc.E * c.vdot.segment<2>(3) + tc.omegadot_bias_B;
  const Mat3 Wx = skew(c.omega_B);
  Mat3X Cacc = (skew(wdot) + Wx * Wx) * tc.Cg + 2.0 * Wx * tc.Cgd + tc.Cgdd;
  Cacc.col(ModalIntegrals::kOne) += Dddot_B;
  const double* deltaddot = c.vdot.data() + detail::kTetherModalVelocity;
  for (int j = 0; j < nx; ++j) Cacc(0, mi.u(j)) += deltaddot[mi.modeX(j)];
  for (int j = 0; j < ny; ++j) Cacc(1, mi.v(j)) += deltaddot[mi.modeY(j)];
  for (int j = 0; j < nz; ++j) Cacc(2, mi.v(j)) += deltaddot[mi.modeZ(j)];
  double fl =
      m * fieldDot(mi, Cacc, Cs) + rho * ld * Rdot0.dot(s0) - 0.5 * rho * Rdot0.squaredNorm();
  // Gravity: the label form dV_t/dl = rho v(root) + int rho grad v . T s dx.
  const double mu = model.orbit.mu();
  const detail::GravityField field = detail::pointMassField(mu, T.transpose() * c.D);
  Mat3X Cgrad = field.hessian * tc.Cg;
  Cgrad.col(ModalIntegrals::kOne) += field.gradient;
  fl += rho * field.potential + m * fieldDot(mi, Cgrad, Cs);
  // Strain energy: V_e = V2 + V3 + V4 with V_n of degree n in delta scaling as l^-(n-1).
  if (!tm.tension_only) {
    const Vec3 Ve = detail::tetherStrainEnergyParts(tm, tc);
    fl -= (Ve[0] + 2.0 * Ve[1] + 3.0 * Ve[2]) / l;
  } else {  // dV_e/dl at fixed delta of the quadrature form, by a central difference
    TetherCache probe = tc;
    const double h = 1e-6 * l;
    probe.l = l + h;
    const double Vp = detail::tetherStrainEnergy(tm, probe);
    probe.l = l - h;
    fl += (Vp - detail::tetherStrainEnergy(tm, probe)) / (2.0 * h);
  }
  // The deployer body loses the stowed point mass: -dK_p/dl + dV_p/dl.
  if (k > 0 && model.links[k - 1].rigid.deploys_tether == k) {
    const LinkCache& p = ws.links[k - 1];
    const Vec3& ps = model.links[k - 1].rigid.stow_point_B;
    const Vec3 vs = p.Ddot + p.T * p.omega_B.cross(ps);
    fl += 0.5 * rho * vs.squaredNorm();
    fl -= rho * detail::bodyGravity(mu, 1.0, ps, ps * ps.transpose(), p.T, p.D).potential;
  }
  // Loads and the joint force of the body at the tip (it acts at the tip, dR_tip/dl = T i).
  const LinkLoads& ld_ext = ws.loads[k];
  fl -= l * ld_ext.distributed.dot(T * (Cs * mi.mean)) + ld_ext.force.dot(T.col(0));
  if (k + 1 < model.numLinks()) fl += ws.links[k + 1].lambda.dot(T.col(0));
  return fl;
}

}  // namespace tethys
