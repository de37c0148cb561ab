#include "tethys/invariants.hpp"

#include "../mechanics/links.hpp"

namespace tethys {

double Invariants::energyRelative(double mu) const {
  return energy() - (0.5 * mass * v_cm.squaredNorm() - mu * mass / r_cm.norm());
}

Invariants computeInvariants(const Model& model, const Workspace& ws) {
  Invariants inv;
  const double mu = model.orbit.mu();
  Vec3 first_moment = Vec3::Zero();
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkCache& c = ws.links[k];
    const Mat3& T = c.T;
    Vec3 P, H;
    if (lm.isTether()) {
      const TetherCache& tc = c.tether;
      const ModalIntegrals& mi = lm.tether.modal;
      // Material velocity in the tether frame: T^T Ddot + omega x g + gdot.
      MatX Cv = skew(c.omega_B) * tc.Cg + tc.Cgd;
      Cv.col(ModalIntegrals::kOne) += T.transpose() * c.Ddot;
      const MatX GCvT = mi.gram * Cv.transpose();
      inv.kinetic += 0.5 * c.m * (Cv * GCvT).trace();
      P = c.m * (T * (Cv * mi.mean));
      const Mat3 X = tc.Cg * GCvT;  // int g v^T
      const Vec3 gxv(X(1, 2) - X(2, 1), X(2, 0) - X(0, 2), X(0, 1) - X(1, 0));
      H = c.D.cross(P) + T * (c.m * gxv);
      inv.strain += detail::tetherStrainEnergy(lm.tether, tc);
      inv.dissipation += detail::tetherDissipation(lm.tether, tc);
    } else {
      const Vec3 v_B = T.transpose() * c.Ddot;
      const Vec3& w = c.omega_B;
      inv.kinetic +=
          0.5 * c.m * c.Ddot.squaredNorm() + v_B.dot(w.cross(c.S_B)) + 0.5 * w.dot(c.J_B * w);
      P = c.m * c.Ddot + T * w.cross(c.S_B);
      H = c.D.cross(P) + T * (c.S_B.cross(v_B) + c.J_B * w);
    }
    inv.gravity += gravityPotential(mu, c.m, T * c.S_B, T * c.Pi_B * T.transpose(), c.D, nullptr);
    inv.momentum += P;
    inv.angular_momentum += H;
    inv.mass += c.m;
    first_moment += c.m * c.D + T * c.S_B;
  }
  inv.r_cm = first_moment / inv.mass;
  inv.v_cm = inv.momentum / inv.mass;
  return inv;
}

}  // namespace tethys
