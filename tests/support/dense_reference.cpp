#include "dense_reference.hpp"
#include "chain/workspace.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "chain/length_equation.hpp"
#include "mechanics/links.hpp"
#include "tethys/outputs.hpp"

namespace tethys::testing {

namespace {

using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

std::vector<int> linkRows(const Model& model) {
  std::vector<int> row(model.numLinks() + 1, 0);
  for (int k = 0; k < model.numLinks(); ++k) row[k + 1] = row[k] + model.links[k].nv();
  return row;
}

}  // namespace

DenseSystem assembleDense(const Model& model, const Workspace& ws) {
  const int n = model.numLinks();
  const std::vector<int> row = linkRows(model);
  const int nt = row[n], nq = model.nvel;
  DenseSystem d;
  d.J = MatX::Zero(nt, nq);
  d.c = VecX::Zero(nt);
  d.Mt = MatX::Zero(nt, nt);
  d.ht = VecX::Zero(nt);
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    const LinkCache& lc = ws.data().links[k];
    const int r = row[k], nv = lm.nv();
    d.Mt.block(r, r, nv, nv) = lc.M;
    d.ht.segment(r, nv) = lc.h;
    // Free velocities of this link (all but Ddot, except a free first link).
    const int col = lm.layout.velocities.start - model.npos;
    if (lm.layout.hasRootState()) {
      d.J.block(r, col, 6, 6).setIdentity();
    } else {
      d.J.block(r + 3, col, nv - 3, nv - 3).setIdentity();
      if (lm.parent < 0) {
        d.c.segment<3>(r) = lc.gamma;  // pinned: orbit acceleration
      } else {
        const LinkCache& p = ws.data().links[lm.parent];
        const int rp = row[lm.parent], np = model.links[lm.parent].nv();
        d.J.block(r, 0, 3, nq) = p.B * d.J.block(rp, 0, np, nq);
        d.c.segment<3>(r) = p.B * d.c.segment(rp, np) + lc.gamma;
      }
    }
    // A bead tether's v holds its beads' velocities Ddot + w_j, the state w_j (theory.md 15).
    if (lm.isBeads())
      for (int j = 0; j < lm.tether.beads; ++j) {
        d.J.block(r + 3 + 3 * j, 0, 3, nq) += d.J.block(r, 0, 3, nq);
        d.c.segment<3>(r + 3 + 3 * j) += d.c.segment<3>(r);
      }
  }
  d.M = d.J.transpose() * d.Mt * d.J;
  d.F = d.J.transpose() * (d.ht - d.Mt * d.c);
  return d;
}

VecX stackedLinkAccelerations(const Model& model, const Workspace& ws) {
  const std::vector<int> row = linkRows(model);
  VecX a(row.back());
  for (int k = 0; k < model.numLinks(); ++k)
    a.segment(row[k], model.links[k].nv()) = ws.data().links[k].vdot;
  return a;
}

VecX denseLinkAccelerations(const Model& model, const Workspace& ws) {
  const DenseSystem d = assembleDense(model, ws);
  // The coupled M mixes platform masses, tether inertias ~ m l^2 and modal masses: its
  // condition number reaches 1e10, so the reference is solved in extended precision (with one
  // step of iterative refinement) to stay well below the 1e-9 the test asks of the order-N solve.
  const MatL M = d.M.cast<long double>();
  const VecL F = d.F.cast<long double>();
  const Eigen::LDLT<MatL> ldlt(M);
  VecL qdd = ldlt.solve(F);
  qdd += ldlt.solve(F - M * qdd);
  return d.J * qdd.cast<double>() + d.c;
}

DenseReelSolution denseReelSolve(const Model& model, Workspace& ws) {
  const DenseSystem d = assembleDense(model, ws);
  const std::vector<int> row = linkRows(model);
  const int n = model.numLinks(), nt = row[n], nq = model.nvel;
  const int m = static_cast<int>(ws.data().tension_reels.size());
  // G: the unit tip acceleration of each reel's tether carried down the chain as the joint
  // biases are (D_r'' = B_{r-1} v_{r-1}' + ...); E: each reel's h per unit lddot; a: the
  // coefficients of f_l in its own link's accelerations (f_l is affine in them), b its
  // coefficient of lddot, f0 its value at zero accelerations, all without the joint force at
  // the tip, which G^T (M_t v' - h) supplies.
  MatX G = MatX::Zero(nt, m), E = MatX::Zero(nt, m), A = MatX::Zero(nt, m);
  VecX f0(m), b(m), rhs_l(m);
  for (int i = 0; i < m; ++i) {
    const int k = ws.data().tension_reels[i];
    detail::LinkCache& c = ws.data().links[k];
    if (model.hasChild(k)) {
      G.block(row[k + 1], i, 3, 1) = c.T.col(0);
      for (int r = k + 2; r < n && model.links[r].parent == r - 1; ++r)
        G.block(row[r], i, 3, 1) =
            ws.data().links[r - 1].B * G.block(row[r - 1], i, row[r] - row[r - 1], 1);
      ws.data().links[k + 1].lambda.setZero();
    }
    E.block(row[k], i, c.extra_rhs.size(), 1) = c.extra_rhs;
    // f_l is affine in the accelerations: its coefficients from central differences of a step
    // large enough that f_l's value at rest (dominated by rho v_g, ~1e5 N) does not round them.
    const int nv = model.links[k].nv();
    const double step = 1e6;
    const detail::LinkCache rest = c;
    c.vdot.setZero();
    f0[i] = detail::lengthForce(model, ws, k);
    auto at = [&](int j, double value) {
      c.vdot.setZero();
      c.vdot[j] = value;
      return detail::lengthForce(model, ws, k);
    };
    for (int j = 0; j < nv; ++j) A(row[k] + j, i) = (at(j, step) - at(j, -step)) / (2.0 * step);
    c.vdot.setZero();
    detail::addReelAcceleration(model.links[k].tether, step, c, c.tether);
    const double up = detail::lengthForce(model, ws, k);
    c = rest;
    c.vdot.setZero();
    detail::addReelAcceleration(model.links[k].tether, -step, c, c.tether);
    b[i] = (up - detail::lengthForce(model, ws, k)) / (2.0 * step);
    c = rest;
    // The reel's own forces (T 23): the brake, the spool's friction and inertia.
    rhs_l[i] = detail::reelForce(model.links[k].tether, c.tether.l, c.tether.ldot,
                                 c.tether.reel_force_command);
    b[i] += model.links[k].tether.reel.spool_mass;
  }
  // Assembled in extended precision: the reel rows cancel the tip bodies' masses (hundreds of
  // kg) down to the tether's share (a few kg, the Schur complement).
  const MatL J = d.J.cast<long double>(), Mt = d.Mt.cast<long double>();
  const MatL GL = G.cast<long double>(), EL = E.cast<long double>(), AL = A.cast<long double>();
  const VecL cL = d.c.cast<long double>(), hL = d.ht.cast<long double>();
  MatL AugL(nq + m, nq + m);
  VecL rhsL(nq + m);
  AugL.topLeftCorner(nq, nq) = J.transpose() * Mt * J;
  AugL.topRightCorner(nq, m) = J.transpose() * (Mt * GL - EL);
  AugL.bottomLeftCorner(m, nq) = (GL.transpose() * Mt + AL.transpose()) * J;
  AugL.bottomRightCorner(m, m) =
      GL.transpose() * Mt * GL + AL.transpose() * GL - GL.transpose() * EL;
  AugL.bottomRightCorner(m, m).diagonal() += b.cast<long double>();
  rhsL.head(nq) = J.transpose() * (hL - Mt * cL);
  rhsL.tail(m) =
      (rhs_l - f0).cast<long double>() - GL.transpose() * (Mt * cL - hL) - AL.transpose() * cL;
  DenseReelSolution out;
  out.asymmetry = static_cast<double>((AugL - AugL.transpose()).cwiseAbs().maxCoeff() /
                                      AugL.cwiseAbs().maxCoeff());
  const Eigen::FullPivLU<MatL> lu(AugL);
  VecL x = lu.solve(rhsL);
  x += lu.solve(rhsL - AugL * x);
  const VecX xd = x.cast<double>();
  out.reel_accelerations = xd.tail(m);
  out.link_accelerations = d.J * xd.head(nq) + G * xd.tail(m) + d.c;
  return out;
}

}  // namespace tethys::testing
