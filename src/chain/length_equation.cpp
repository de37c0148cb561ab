// The l equation of a tether (docs/theory.md 4.3, T 15): the generalized force f_l that holds
// its length to the prescribed l(t), l treated as a coordinate with a multiplier, evaluated after
// the solve from the link terms of the same evaluation (the link's force field and strain
// energy) and the solved accelerations and joint forces.
#include "chain/length_equation.hpp"
#include "chain/workspace.hpp"
#include "mechanics/gravity.hpp"
#include "mechanics/links.hpp"

namespace tethys {

namespace {

// sum_rows int A_r B_r dxi for a coefficient field A (3 x nb) and GBt = G B^T (nb x 3) of B.
double fieldDot(const Mat3X& A, const MatX3& GBt) {
  double sum = 0.0;
  for (int b = 0; b < A.cols(); ++b) sum += A.col(b).dot(GBt.row(b));
  return sum;
}

// The material acceleration field (body frame, over the basis) of the link accelerations vdot:
// the part of it linear in vdot (D'', the tether frame's angular acceleration, delta'').
void accelerationField(const ModalIntegrals& mi, const LinkCache& c, const double* vdot,
                       Mat3X& Cacc) {
  const TetherCache& tc = c.tether;
  const Vec3 wdot = tc.E * Eigen::Vector2d(vdot[3], vdot[4]);
  Cacc.noalias() = skew(wdot) * tc.Cg;
  Cacc.col(ModalIntegrals::kOne) += c.T.transpose() * Vec3(vdot[0], vdot[1], vdot[2]);
  const double* deltaddot = vdot + detail::kTetherModalVelocity;
  for (int j = 0; j < mi.nx; ++j) Cacc(0, mi.u(j)) += deltaddot[mi.modeX(j)];
  for (int j = 0; j < mi.ny; ++j) Cacc(1, mi.v(j)) += deltaddot[mi.modeY(j)];
  for (int j = 0; j < mi.nz; ++j) Cacc(2, mi.v(j)) += deltaddot[mi.modeZ(j)];
}

}  // namespace

namespace detail {

double lengthForceResponse(const Model& model, const Workspace& ws, int k, const double* dvdot,
                           const Vec3& dlambda_tip, double dlddot) {
  const LinkCache& c = ws.data().links[k];
  const LengthScratch& s = c.tether.length_scratch;  // s and G s^T of tetherLengthColumn
  const int nv = model.links[k].nv();
  // The mass matrix is symmetric in (v, l)
  // (MassMatrix.ReelInertiaIsTheKineticEnergysSchurComplement,
  // ChainSolve.MatchesDenseWithFreeLengths): f_l's coefficients of the link accelerations are
  // minus the link's h per unit lddot, m int (dR/dv)^T T s dxi (T 32). Its lddot coefficient is
  // m int s . s dxi (the gddot bias of T 4 is lddot s).
  double df = dlddot != 0.0 ? dlddot * c.m * fieldDot(s.Cs, s.GBt) : 0.0;
  for (int i = 0; i < nv; ++i) df -= c.extra_rhs[i] * dvdot[i];
  if (model.hasChild(k)) df += dlambda_tip.dot(c.T.col(0));
  return df;
}

double lengthForceOnLengthField(const Model& model, const Workspace& ws, int k) {
  const TetherModel& tm = model.links[k].tether;
  const ModalIntegrals& mi = tm.modal();
  const LinkCache& c = ws.data().links[k];
  const TetherCache& tc = c.tether;
  LengthScratch& s = tc.length_scratch;
  // s0 = T (i + Phi'(0) delta / l) and Rdot(0) = Ddot + ldot s0, the velocity of the material
  // entering at the root.
  const Vec3 s0 = c.T * endTangent(mi, tc, 0);
  const Vec3 Rdot0 = c.Ddot + tc.ldot * s0;
  // f_l = d/dt dK/dldot - dK/dl + dV/dl - Q_l (T 15). The field part, m int (a - f) . s dxi, takes
  // the force per unit mass f of the link terms (T 8: the inertial bias, gravity as the label
  // form dV_t/dl = rho v(root) + int rho grad v . T s dx, the distributed load) and the material
  // acceleration linear in the solved accelerations; f was built at tc.force_field_lddot, and
  // a reel's lddot solved since adds (lddot - that) s to the bias.
  const double rho = tm.density, ld = tc.ldot, m = c.m;
  // (The field is formed before its product with s: its terms at gravity's scale cancel there.)
  accelerationField(mi, c, c.vdot.data(), s.Cacc);
  s.Cacc -= tc.Cf;
  s.Cacc += (tc.lddot - tc.force_field_lddot) * s.Cs;
  double fl =
      m * fieldDot(s.Cacc, s.GBt) + rho * ld * Rdot0.dot(s0) - 0.5 * rho * Rdot0.squaredNorm();
  const double mu = model.orbit.mu();
  fl += rho * pointMassField(mu, c.T.transpose() * c.D).potential;
  // Strain energy at fixed delta (V_n of degree n in delta scales as l^-(n-1)).
  fl += strainEnergyLengthDerivative(tm, tc);
  fl += c.environment.length_force;  // the environment's share (T 36), from the link terms
  // The deployer body loses the stowed point mass: -dK_p/dl + dV_p/dl.
  if (k > 0 && model.links[k - 1].rigid.deploys_tether == k) {
    const LinkCache& p = ws.data().links[k - 1];
    const Vec3& ps = model.links[k - 1].rigid.stow_point_B;
    const Vec3 vs = p.Ddot + p.T * p.omega_B.cross(ps);
    fl += 0.5 * rho * vs.squaredNorm();
    fl -= rho * pointMassField(mu, p.D + p.T * ps).potential;  // v_g at the stow point
    fl -= rho * p.environment.stow_potential;                  // and the zonal terms' (T 36)
  }
  // The load and the joint force of the body at the tip (they act at the tip, dR_tip/dl = T i).
  fl -= ws.data().loads[k].force.dot(c.T.col(0));
  if (model.hasChild(k)) fl += ws.data().links[k + 1].lambda.dot(c.T.col(0));
  return fl;
}

double lengthForce(const Model& model, const Workspace& ws, int k) {
  const ModalIntegrals& mi = model.links[k].tether.modal();
  const TetherCache& tc = ws.data().links[k].tether;
  LengthScratch& s = tc.length_scratch;  // (allocation free)
  // s(xi) = i + (1 - xi) Phi' delta / l: d R / d l at a fixed material point, and int B s^T dxi.
  materialLengthField(mi, tc, s.Cs, s.GBt);
  return lengthForceOnLengthField(model, ws, k);
}

}  // namespace detail

}  // namespace tethys
