#include "dense_reference.hpp"

#include <Eigen/Cholesky>

namespace tethys::testing {

DenseSystem assembleDense(const Model& model, const Workspace& ws) {
  const int n = model.numLinks();
  std::vector<int> row(n + 1, 0);
  for (int k = 0; k < n; ++k) row[k + 1] = row[k] + model.links[k].nv();
  const int nt = row[n], nq = model.nvel;
  DenseSystem d;
  d.J = MatX::Zero(nt, nq);
  d.c = VecX::Zero(nt);
  d.Mt = MatX::Zero(nt, nt);
  d.ht = VecX::Zero(nt);
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    const LinkCache& lc = ws.links[k];
    const int r = row[k], nv = lm.nv();
    d.Mt.block(r, r, nv, nv) = lc.M;
    d.ht.segment(r, nv) = lc.h;
    // Free velocities of this link (all but Ddot, except a free first link).
    const int col = lm.layout.velocities.start - model.npos;
    if (lm.layout.hasRootState()) {
      d.J.block(r, col, 6, 6).setIdentity();
    } else {
      d.J.block(r + 3, col, nv - 3, nv - 3).setIdentity();
      if (k == 0) {
        d.c.segment<3>(r) = lc.gamma;  // pinned: orbit acceleration
      } else {
        const LinkCache& p = ws.links[k - 1];
        const int rp = row[k - 1];
        d.J.block(r, 0, 3, nq) = p.B * d.J.block(rp, 0, model.links[k - 1].nv(), nq);
        d.c.segment<3>(r) = p.B * d.c.segment(rp, model.links[k - 1].nv()) + lc.gamma;
      }
    }
  }
  d.M = d.J.transpose() * d.Mt * d.J;
  d.F = d.J.transpose() * (d.ht - d.Mt * d.c);
  return d;
}

VecX denseLinkAccelerations(const Model& model, const Workspace& ws) {
  const DenseSystem d = assembleDense(model, ws);
  // The coupled M mixes platform masses, tether inertias ~ m l^2 and modal masses: its
  // condition number reaches 1e10, so the reference is solved in extended precision (with one
  // step of iterative refinement) to stay well below the 1e-9 the test asks of the order-N solve.
  using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const MatL M = d.M.cast<long double>();
  const VecL F = d.F.cast<long double>();
  const Eigen::LDLT<MatL> ldlt(M);
  VecL qdd = ldlt.solve(F);
  qdd += ldlt.solve(F - M * qdd);
  return d.J * qdd.cast<double>() + d.c;
}

}  // namespace tethys::testing
