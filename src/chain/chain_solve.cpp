// The joint forces of the chain (eqs. 49-52): per-link solves with the link's mass matrix, then
// a block-tridiagonal (Thomas) sweep in the 3 x 3 joint forces.
#include <cassert>
#include <limits>

#include "../mechanics/links.hpp"
#include "passes.hpp"

namespace tethys {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The first joint of the chain: joint 0 prescribes a pinned first link's motion; a free first
// link has no joint at its root.
int firstJoint(const Model& model) {
  return model.links[0].layout.hasRootState() ? 1 : 0;
}

// What the sweep needs of link k besides [Y, Z, u]: B Z and B u, from BZu = B [Z, u].
void storeSweepProducts(LinkCache& c, const Eigen::Matrix<double, 3, 4>& BZu) {
  c.BZ = BZu.leftCols<3>();
  c.Bu = BZu.col(3);
}

// Fills c.solved with [A^T, B^T, h, 0], A = [I 0] (the joint at the root acts on Ddot).
void loadLinkRhs(LinkCache& c) {
  const int nv = static_cast<int>(c.h.size());
  for (int i = 0; i < nv; ++i) {
    double* row = c.solved.row(i).data();
    for (int j = 0; j < 3; ++j) row[j] = i == j ? 1.0 : 0.0;
    for (int j = 0; j < 3; ++j) row[3 + j] = c.B(j, i);
    row[6] = c.h[i];
    row[7] = c.extra_rhs[i];
  }
}

// [Y, Z, u] = M^-1 [A^T, B^T, h] and the products B Z, B u that the sweep needs, with the link's
// size known at compile time (small_cholesky.hpp). Both link types have M = [m I, C; C^T, M_qq]
// in (Ddot, attitude and modal rates): Ddot is eliminated in closed form and only the Schur
// complement S = M_qq - C^T C / m (3 x 3 for a rigid body, (2 + nf) square for a tether) is
// factored. For a right-hand side [R1; R2]: X2 = S^-1 (R2 - C^T R1 / m), X1 = (R1 - C X2) / m.
template <int NV>
void solveLinkFixed(LinkCache& c) {
  constexpr int NQ = NV - 3;
  using RowsQ = Eigen::Matrix<double, NQ, 8, Eigen::RowMajor>;
  using Rows3 = Eigen::Matrix<double, 3, 8, Eigen::RowMajor>;
  const Eigen::Map<const Eigen::Matrix<double, NV, NV>> M(c.M.data());
  const Eigen::Map<const Eigen::Matrix<double, 3, NV>> B(c.B.data());
  const Eigen::Map<const Eigen::Matrix<double, NV, 1>> h(c.h.data());
  const Eigen::Map<const Eigen::Matrix<double, NV, 1>> extra(c.extra_rhs.data());
  const double inv_m = 1.0 / M(0, 0);
  // The translational block is m I by construction (a non-finite state makes it NaN, which the
  // factorization below reports).
  assert(!M.allFinite() ||
         (Mat3(M.template topLeftCorner<3, 3>()) - M(0, 0) * Mat3::Identity()).isZero(0.0));
  const Eigen::Matrix<double, 3, NQ> C = M.template topRightCorner<3, NQ>();
  const Eigen::Matrix<double, NQ, NQ> S =
      M.template bottomRightCorner<NQ, NQ>() - inv_m * C.transpose().lazyProduct(C);
  SmallCholesky<NQ> factor;
  if (!(M(0, 0) > 0.0) || !factor.factor(S.data())) {
    c.solved.setConstant(kNaN);  // not positive definite: caught as a non-finite derivative
    c.BZ.setConstant(kNaN);
    return;
  }
  // Both link types have B = [I, B_q] (the next joint moves with Ddot: rigidLinkTerms,
  // tipJointJacobian) and A = [I, 0], so the Ddot rows of [A^T, B^T, h, 0] are [I, I, h_1, e_1]
  // and R2 - C^T R1 / m is [-C^T / m, B_q^T - C^T / m, h_2 - C^T h_1 / m, e_2 - C^T e_1 / m].
  assert(!B.allFinite() || (Mat3(B.template leftCols<3>()) - Mat3::Identity()).isZero(0.0));
  Rows3 R1;  // rows of [A^T, B^T, h, 0] for Ddot
  R1 << Mat3::Identity(), Mat3::Identity(), h.template head<3>(), extra.template head<3>();
  const Eigen::Matrix<double, NQ, 3> Ct_m = inv_m * C.transpose();
  RowsQ X2;  // rows for the other coordinates, then the solution there
  X2.template leftCols<3>() = -Ct_m;
  X2.template middleCols<3>(3) = B.template rightCols<NQ>().transpose() - Ct_m;
  X2.col(6) = h.template tail<NQ>() - Ct_m * h.template head<3>();
  X2.col(7) = extra.template tail<NQ>() - Ct_m * extra.template head<3>();
  factor.template solveInPlace<8>(X2.data());
  // The products below go row by row over the 8-wide rows (whole vector registers): a
  // coefficient-based product of these row-major blocks would take strided columns.
  Eigen::Map<Eigen::Matrix<double, NV, 8, Eigen::RowMajor>> X(c.solved.data());
  for (int r = 0; r < 3; ++r) {  // X1 = (R1 - C X2) / m
    Eigen::Matrix<double, 1, 8> row = R1.row(r);
    for (int i = 0; i < NQ; ++i) row -= C(r, i) * X2.row(i);
    X.row(r) = inv_m * row;
  }
  X.template bottomRows<NQ>() = X2;
  // B [Z, u] = [Z, u]_1 + B_q [Z, u]_2 (columns 3-6 of X).
  Eigen::Matrix<double, 3, 4> BZu;
  for (int r = 0; r < 3; ++r) {
    Eigen::Matrix<double, 1, 4> row = X.row(r).template segment<4>(3);
    for (int i = 0; i < NQ; ++i) row += B(r, 3 + i) * X2.row(i).template segment<4>(3);
    BZu.row(r) = row;
  }
  storeSweepProducts(c, BZu);
}

void solveLinkDynamic(LinkCache& c) {
  c.llt.compute(c.M);
  if (c.llt.info() != Eigen::Success) {
    c.solved.setConstant(kNaN);
    c.BZ.setConstant(kNaN);
    return;
  }
  loadLinkRhs(c);
  c.llt.solveInPlace(c.solved);
  Eigen::Matrix<double, 3, 4> BZu;
  BZu.noalias() = c.B * c.solved.middleCols<4>(3);
  storeSweepProducts(c, BZu);
}

// The sizes of the shipped link types (hasFixedSizeSolver); other sizes take Eigen's dynamic-size
// solver.
void solveLink(LinkCache& c) {
  switch (c.M.rows()) {
    case 6:
      return solveLinkFixed<6>(c);
    case 8:
      return solveLinkFixed<8>(c);
    case 11:
      return solveLinkFixed<11>(c);
    case 14:
      return solveLinkFixed<14>(c);
    default:
      assert(!detail::hasFixedSizeSolver(static_cast<int>(c.M.rows())));
      return solveLinkDynamic(c);
  }
}

}  // namespace

namespace detail {

bool eliminateJoint(const Model& model, Workspace& ws, int k) {
  const int n = model.numLinks();
  const int first = firstJoint(model);
  LinkCache& c = ws.links[k];
  solveLink(c);  // c.solved = [Y, Z, u, 0], c.BZ, c.Bu
  if (k < first) return true;
  // Block-tridiagonal system P^T M^-1 P lambda = rhs in the joint forces (eq. 51), solved by a
  // block Cholesky (Thomas) sweep: this is the forward elimination of joint k.
  Mat3 diag = c.solved.topLeftCorner<3, 3>();          // A Y
  if (k >= 1) diag += ws.links[k - 1].BZ;              // B_{k-1} Z_{k-1}
  if (k + 1 < n) c.off = -c.solved.block<3, 3>(0, 3);  // -A Z: couples joint k with k + 1
  if (k > first) {
    const LinkCache& p = ws.links[k - 1];
    c.coupling = p.off;
    p.schur_factor.solveInPlace<3>(c.coupling.data());  // S_{k-1}^-1 off_{k-1}
    diag.noalias() -= p.off.transpose() * c.coupling;
  }
  eliminateJointRhs(model, ws, k);
  return c.schur_factor.factor(diag.data());
}

void eliminateJointRhs(const Model& model, Workspace& ws, int k) {
  const int first = firstJoint(model);
  LinkCache& c = ws.links[k];
  if (k < first) return;
  c.rhs = c.gamma - c.solved.block<3, 1>(0, 6);  // gamma - A u
  if (k >= 1) c.rhs += ws.links[k - 1].Bu;
  if (k > first) c.rhs.noalias() -= c.coupling.transpose() * ws.links[k - 1].rhs;
}

void substituteJoint(const Model& model, Workspace& ws, int k, bool definite) {
  const int n = model.numLinks();
  const int first = firstJoint(model);
  LinkCache& c = ws.links[k];
  const Vec3 next = k + 1 < n ? ws.links[k + 1].lambda : Vec3::Zero();
  if (k < first) {
    c.lambda.setZero();
  } else if (!definite) {
    c.lambda.setConstant(kNaN);
  } else {
    Vec3 r = c.rhs;
    if (k + 1 < n) r.noalias() -= c.off * next;
    c.schur_factor.solveInPlace<1>(r.data());
    c.lambda = r;
  }
  // vdot = u + Y lambda_k - Z lambda_{k+1}: one dot product per row of [Y, Z, u, 0].
  Eigen::Matrix<double, 8, 1> coef;
  coef << c.lambda, -next, 1.0, 0.0;
  for (int i = 0; i < c.vdot.size(); ++i) c.vdot[i] = c.solved.row(i).dot(coef.transpose());
}

void chainResponse(const Model& model, Workspace& ws, int j, int column) {
  const int n = model.numLinks();
  const int first = firstJoint(model);
  LinkCache& reel = ws.links[j];
  // The link solve of the reel's tether carried M^-1 (its h per unit lddot) in column 7.
  const auto du = reel.solved.col(7);
  // Forward: the joints' right-hand sides change from joint j on (eliminateJoint's sweep with
  // u changed at link j and gamma at joint j + 1: D'' at the tip gains T i lddot).
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    c.response_rhs.setZero();
    if (k < first || k < j) continue;
    if (k == j) c.response_rhs -= Vec3(du[0], du[1], du[2]);  // -A du
    if (k == j + 1) c.response_rhs += reel.T.col(0) + reel.B * du;
    if (k > first) {
      const LinkCache& p = ws.links[k - 1];
      Vec3 r = p.response_rhs;
      p.schur_factor.solveInPlace<1>(r.data());
      c.response_rhs.noalias() -= p.off.transpose() * r;  // X^T r with X = S^-1 off, S symmetric
    }
  }
  // Backward: the joint forces' and the accelerations' changes.
  Vec3 next = Vec3::Zero();
  for (int k = n - 1; k >= 0; --k) {
    LinkCache& c = ws.links[k];
    Vec3 dl = Vec3::Zero();
    if (k >= first) {
      dl = c.response_rhs;
      if (k + 1 < n) dl.noalias() -= c.off * next;
      c.schur_factor.solveInPlace<1>(dl.data());
    }
    auto dv = c.vdot_response.col(column);
    for (int i = 0; i < dv.size(); ++i)
      dv[i] = c.solved.row(i).head<3>().dot(dl) - c.solved.row(i).segment<3>(3).dot(next) +
              (k == j ? du[i] : 0.0);
    c.lambda_response.col(column) = dl;
    next = dl;
  }
}

}  // namespace detail

void solveChain(const Model& model, Workspace& ws) {
  const int n = model.numLinks();
  bool definite = true;
  for (int k = 0; k < n; ++k) definite = detail::eliminateJoint(model, ws, k) && definite;
  for (int k = n - 1; k >= 0; --k) detail::substituteJoint(model, ws, k, definite);
  detail::solveTensionReels(model, ws);
}

}  // namespace tethys
