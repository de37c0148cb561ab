// The joint forces of the chain (eqs. 49-52): per-link solves with the link's mass matrix, then
// a block-tridiagonal (Thomas) sweep in the 3 x 3 joint forces.
#include <cassert>
#include <cmath>
#include <limits>
#include <type_traits>

#include "chain/passes.hpp"
#include "mechanics/links.hpp"

namespace tethys {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whether joint k is coupled with the joint of its parent in the joints' system (eq. 51): both
// exist (a free root has no joint; theory.md 4.2, 7.4).
bool coupledToParent(const Model& model, int k) {
  return model.links[k].layout.coupled_to_parent;
}

// Calls solve with the link's nq = nv - 3 as a compile-time constant for the sizes of the shipped
// link types (hasFixedSizeSolver), as kRuntimeSize otherwise.
template <class Solve>
decltype(auto) withLinkSize(int nq, Solve&& solve) {
  switch (nq) {
    case 3:
      return solve(std::integral_constant<int, 3>{});
    case 5:
      return solve(std::integral_constant<int, 5>{});
    case 8:
      return solve(std::integral_constant<int, 8>{});
    case 11:
      return solve(std::integral_constant<int, 11>{});
    default:
      assert(!detail::hasFixedSizeSolver(nq + 3));
      return solve(std::integral_constant<int, kRuntimeSize>{});
  }
}

// Eigen's size for a link-size template argument (kRuntimeSize: Eigen::Dynamic).
constexpr int eigenSize(int nq, int extra) {
  return nq == kRuntimeSize ? Eigen::Dynamic : nq + extra;
}

template <int NQ>
using ForwardRows = Eigen::Map<Eigen::Matrix<double, eigenSize(NQ, 0), 8, Eigen::RowMajor>>;
template <int NQ>
using ConstForwardRows =
    Eigen::Map<const Eigen::Matrix<double, eigenSize(NQ, 0), 8, Eigen::RowMajor>>;

// A right-hand side's rows below Ddot after the elimination of Ddot (T 14b):
// v~_2 = v_2 - C^T v_1 / m, into column `out` of F.
template <int NQ, class CoverM, class Vector, class Column>
void writeReducedRhs(const CoverM& C_m, const Vector& v, int nq, Column out) {
  out = v.template segment<eigenSize(NQ, 0)>(3, nq) -
        C_m.transpose().lazyProduct(v.template head<3>());
}

// A u and B u from F_Y^T g and F_Z^T g, g being h's column of F (T 14b).
void storeForceProducts(LinkCache& c, const Eigen::Matrix<double, 6, 1>& FtG) {
  const Vec3 h1_m = c.inv_mass * c.rhs_top.col(0);
  c.Au = h1_m + FtG.head<3>();
  c.Bu = h1_m + FtG.tail<3>();
}

// Link k's blocks of the joints' system: A M^-1 A^T and A M^-1 B^T.
struct LinkBlocks {
  Mat3 AY, AZ;
};

// The link's solve (T 14a-b): S = M_qq - C^T C / m = L L^T, F = L^-1 (R_2 - C^T R_1 / m) for
// R = [A^T, B^T, h, e], and from them the products the sweep needs (c.BZ, c.Au, c.Bu, and the
// blocks returned). Returns false if M is not positive definite.
template <int NQ>
bool factorLinkSized(LinkCache& c, LinkBlocks& blocks) {
  constexpr int NV = eigenSize(NQ, 3), Q = eigenSize(NQ, 0);
  const int nv = static_cast<int>(c.h.size()), nq = nv - 3;
  const Eigen::Map<const Eigen::Matrix<double, NV, NV>> M(c.M.data(), nv, nv);
  const Eigen::Map<const Eigen::Matrix<double, 3, NV>> B(c.B.data(), 3, nv);
  const Eigen::Map<const Eigen::Matrix<double, NV, 1>> h(c.h.data(), nv);
  const Eigen::Map<const Eigen::Matrix<double, NV, 1>> e(c.extra_rhs.data(), nv);
  // The translational block is m I by construction, and both link types have B = [I, B_q] (the
  // next joint moves with Ddot: rigidLinkTerms, tipJointJacobian) and A = [I, 0], so R_1 =
  // [I, I, h_1, e_1]. (A non-finite state makes M NaN, which the factorization reports.)
  assert(!M.allFinite() ||
         (Mat3(M.template topLeftCorner<3, 3>()) - M(0, 0) * Mat3::Identity()).isZero(0.0));
  assert(!B.allFinite() || (Mat3(B.template leftCols<3>()) - Mat3::Identity()).isZero(0.0));
  if (!(M(0, 0) > 0.0)) return false;
  c.inv_mass = 1.0 / M(0, 0);
  Eigen::Map<Eigen::Matrix<double, 3, Q>> C_m(c.C_over_m.data(), 3, nq);
  C_m = c.inv_mass * M.template topRightCorner<3, Q>(3, nq);
  // S in a local for a compile-time size, in the cache's scratch otherwise (no allocation).
  Eigen::Matrix<double, Q, Q> S_local;
  Eigen::Map<Eigen::Matrix<double, Q, Q>> S(
      NQ == kRuntimeSize ? c.schur_scratch.data() : S_local.data(), nq, nq);
  S = M.template bottomRightCorner<Q, Q>(nq, nq) -
      M.template topRightCorner<3, Q>(3, nq).transpose().lazyProduct(C_m);
  double* L = c.link_factor.data();
  if (!cholesky::factor<NQ>(nq, S.data(), L)) return false;
  ForwardRows<NQ> F(c.forward.data(), nq, 8);
  F.template leftCols<3>() = -C_m.transpose();
  F.template middleCols<3>(3) = B.template rightCols<Q>(nq).transpose() - C_m.transpose();
  writeReducedRhs<NQ>(C_m, h, nq, F.col(6));
  writeReducedRhs<NQ>(C_m, e, nq, F.col(7));
  c.rhs_top << h.template head<3>(), e.template head<3>();
  cholesky::solveLower<NQ, 8>(nq, L, F.data(), 8);
  // [A; B] M^-1 [A^T, B^T, h] = R_1^T [I, I, h_1] / m + F_YZ^T F, F_YZ = F's first six columns:
  // a sum of rank-one terms over F's rows, each an update of whole 8-wide rows (measured 1-2 %
  // faster than updating only the entries used, though more instructions).
  Eigen::Matrix<double, 6, 8, Eigen::RowMajor> G = Eigen::Matrix<double, 6, 8>::Zero();
  for (int i = 0; i < nq; ++i) {
    const Eigen::Matrix<double, 1, 8> row = F.row(i);
    for (int a = 0; a < 6; ++a) G.row(a) += row[a] * row;
  }
  const Mat3 inv_m_I = c.inv_mass * Mat3::Identity();
  blocks.AY = inv_m_I + G.block<3, 3>(0, 0);
  blocks.AZ = inv_m_I + G.block<3, 3>(0, 3);
  c.BZ = inv_m_I + G.block<3, 3>(3, 3);
  storeForceProducts(c, G.col(6));
  return true;
}

// The block Thomas factors of a link's M + gamma^2 K + gamma C that is block-tridiagonal in its
// points (T 99): S_0 = D_0, S_j = D_j - O_{j-1}^T S_{j-1}^-1 O_{j-1}. False if a pivot is not
// positive definite.
bool factorPointBlocks(LinkCache& c) {
  const int last = static_cast<int>(c.point_diag.size()) - 1;
  Mat3 S = c.point_diag[0];
  for (int j = 0;; ++j) {
    if (!c.point_pivot[j].factor(S.data())) return false;
    if (j == last) return true;
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> gain = c.point_off[j];
    c.point_pivot[j].solveInPlace<3>(gain.data());
    c.point_gain[j + 1] = gain;
    S = c.point_diag[j + 1] - c.point_off[j].transpose() * gain;
  }
}

// x = M^-1 b in place (3 (N + 1) entries) from those factors.
void solvePointBlocks(const LinkCache& c, double* x) {
  const int last = static_cast<int>(c.point_diag.size()) - 1;
  for (int j = 1; j <= last; ++j)
    Vec3::Map(x + 3 * j) -= c.point_gain[j].transpose() * Vec3::Map(x + 3 * (j - 1));
  c.point_pivot[last].solveInPlace<1>(x + 3 * last);
  for (int j = last - 1; j >= 0; --j) {
    Vec3::Map(x + 3 * j) -= c.point_off[j] * Vec3::Map(x + 3 * (j + 1));
    c.point_pivot[j].solveInPlace<1>(x + 3 * j);
  }
}

// A point-coupled link's A u and B u: M^-1 h's first and last blocks (c.vdot as scratch).
void storePointForceProducts(LinkCache& c) {
  const int last = static_cast<int>(c.point_diag.size()) - 1;
  c.vdot = c.h;
  solvePointBlocks(c, c.vdot.data());
  c.Au = c.vdot.head<3>();
  c.Bu = c.vdot.segment<3>(3 * last);
}

// Its blocks A M^-1 A^T, A M^-1 B^T and B M^-1 B^T: M^-1's corner blocks, by solves for the unit
// columns at its first and last points.
bool factorPointCoupledLink(LinkCache& c, LinkBlocks& blocks) {
  if (!factorPointBlocks(c)) return false;
  const int last = static_cast<int>(c.point_diag.size()) - 1;
  for (int a = 0; a < 3; ++a) {
    c.vdot.setZero();
    c.vdot[a] = 1.0;
    solvePointBlocks(c, c.vdot.data());
    blocks.AY.col(a) = c.vdot.head<3>();
    c.vdot.setZero();
    c.vdot[3 * last + a] = 1.0;
    solvePointBlocks(c, c.vdot.data());
    blocks.AZ.col(a) = c.vdot.head<3>();
    c.BZ.col(a) = c.vdot.segment<3>(3 * last);
  }
  storePointForceProducts(c);
  return true;
}

// A u and B u of a bead link's diagonal M (T 95): its first and last blocks of M^-1 h.
void storeDiagonalForceProducts(LinkCache& c) {
  c.Au = c.h.head<3>() / c.beads.masses.exit;
  c.Bu = c.h.tail<3>() / c.beads.masses.last;
}

// A link whose M is diagonal in 3 x 3 blocks m_j I (a bead tether's masses, T 91, T 95): A picks
// the first block, B the last, so A M^-1 A^T = I / m_0, A M^-1 B^T = 0, B M^-1 B^T = I / m_N,
// and M^-1 h block by block. In the Newton matrix its M + gamma^2 K + gamma C couples the
// points (T 99).
bool factorDiagonalLink(LinkCache& c, LinkBlocks& blocks) {
  if (c.point_coupled) return factorPointCoupledLink(c, blocks);
  const detail::BeadMasses& m = c.beads.masses;
  if (!(m.inner > 0.0 && std::isfinite(m.inner))) return false;
  blocks.AY = Mat3::Identity() / m.exit;
  blocks.AZ.setZero();
  c.BZ = Mat3::Identity() / m.last;
  storeDiagonalForceProducts(c);
  return true;
}

bool factorLink(LinkCache& c, LinkBlocks& blocks) {
  if (c.diagonal_mass) return factorDiagonalLink(c, blocks);
  return withLinkSize(static_cast<int>(c.forward.rows()),
                      [&](auto nq) { return factorLinkSized<decltype(nq)::value>(c, blocks); });
}

// vdot = M^-1 R coef from the link's solve (T 14b): coef = [lambda_k; -lambda_{k+1}; s_h; s_e]
// gives M^-1 (A^T lambda_k - B^T lambda_{k+1} + s_h h + s_e e). vdot has nv entries.
void linkAccelerations(const LinkCache& c, const Eigen::Matrix<double, 8, 1>& coef, double* vdot) {
  if (c.diagonal_mass) {  // (T 95, T 99; no tension reel drives such a link: e = 0)
    const int last = static_cast<int>(c.beads.offset.cols());
    for (int j = 0; j <= last; ++j) {
      Vec3 r = coef[6] * c.h.segment<3>(3 * j) + coef[7] * c.extra_rhs.segment<3>(3 * j);
      if (j == 0) r += coef.head<3>();
      if (j == last) r += coef.segment<3>(3);
      Vec3::Map(vdot + 3 * j) = c.point_coupled ? r : Vec3(r / c.beads.masses.of(j, last));
    }
    if (c.point_coupled) solvePointBlocks(c, vdot);
    return;
  }
  withLinkSize(static_cast<int>(c.forward.rows()), [&](auto size) {
    constexpr int NQ = decltype(size)::value, Q = eigenSize(NQ, 0);
    const int nq = static_cast<int>(c.forward.rows());
    const ConstForwardRows<NQ> F(c.forward.data(), nq, 8);
    Eigen::Map<Eigen::Matrix<double, Q, 1>> x2(vdot + 3, nq);
    x2 = F.lazyProduct(coef);  // L^-1 (r_2 - C^T r_1 / m)
    cholesky::solveUpper<NQ, 1>(nq, c.link_factor.data(), x2.data(), 1);
    const Eigen::Map<const Eigen::Matrix<double, 3, Q>> C_m(c.C_over_m.data(), 3, nq);
    const Vec3 r1 = coef.head<3>() + coef.segment<3>(3) + c.rhs_top * coef.tail<2>();
    Vec3::Map(vdot) = c.inv_mass * r1 - C_m.lazyProduct(x2);
  });
}

}  // namespace

namespace detail {

bool eliminateJoint(const Model& model, WorkspaceData& ws, int k) {
  LinkCache& c = ws.links[k];
  LinkBlocks blocks;
  if (!factorLink(c, blocks)) {  // not positive definite: the accelerations come out NaN
    c.forward.setConstant(kNaN);
    c.BZ.setConstant(kNaN);
    c.Bu.setConstant(kNaN);
    c.Au.setConstant(kNaN);
    return false;
  }
  if (!model.hasJoint(k)) return true;
  // Block-tridiagonal system P^T M^-1 P lambda = rhs in the joint forces (eq. 51), solved by a
  // block Cholesky (Thomas) sweep: this is the forward elimination of joint k.
  const int parent = model.links[k].parent;
  Mat3 diag = blocks.AY;
  if (parent >= 0) diag += ws.links[parent].BZ;  // B_{k-1} Z_{k-1}
  if (model.hasChild(k)) c.off = -blocks.AZ;     // couples joint k with k + 1
  if (coupledToParent(model, k)) {
    const LinkCache& p = ws.links[parent];
    c.coupling = p.off;
    p.schur_factor.solveInPlace<3>(c.coupling.data());  // S_{k-1}^-1 off_{k-1}
    diag.noalias() -= p.off.transpose() * c.coupling;
  }
  eliminateJointRhs(model, ws, k);
  return c.schur_factor.factor(diag.data());
}

void solveLinkForce(LinkCache& c) {
  if (c.diagonal_mass)
    return c.point_coupled ? storePointForceProducts(c) : storeDiagonalForceProducts(c);
  withLinkSize(static_cast<int>(c.forward.rows()), [&](auto size) {
    constexpr int NQ = decltype(size)::value, Q = eigenSize(NQ, 0);
    const int nq = static_cast<int>(c.forward.rows());
    const Eigen::Map<const Eigen::Matrix<double, eigenSize(NQ, 3), 1>> h(c.h.data(), nq + 3);
    const Eigen::Map<const Eigen::Matrix<double, 3, Q>> C_m(c.C_over_m.data(), 3, nq);
    ForwardRows<NQ> F(c.forward.data(), nq, 8);
    c.rhs_top.col(0) = h.template head<3>();
    writeReducedRhs<NQ>(C_m, h, nq, F.col(6));
    cholesky::solveLower<NQ, 1>(nq, c.link_factor.data(), F.data() + 6, 8);
    storeForceProducts(c, F.template leftCols<6>().transpose().lazyProduct(F.col(6)));
  });
}

void eliminateJointRhs(const Model& model, WorkspaceData& ws, int k) {
  LinkCache& c = ws.links[k];
  if (!model.hasJoint(k)) return;
  const int parent = model.links[k].parent;
  c.rhs = c.gamma - c.Au;
  if (parent >= 0) c.rhs += ws.links[parent].Bu;
  if (coupledToParent(model, k)) c.rhs.noalias() -= c.coupling.transpose() * ws.links[parent].rhs;
}

void substituteJoint(const Model& model, WorkspaceData& ws, int k, bool definite) {
  LinkCache& c = ws.links[k];
  const bool child = model.hasChild(k);
  const Vec3 next = child ? ws.links[k + 1].lambda : Vec3::Zero();
  if (!model.hasJoint(k)) {
    c.lambda.setZero();
  } else if (!definite) {
    c.lambda.setConstant(kNaN);
  } else {
    Vec3 r = c.rhs;
    if (child) r.noalias() -= c.off * next;
    c.schur_factor.solveInPlace<1>(r.data());
    c.lambda = r;
  }
  // vdot = M^-1 (h + A^T lambda_k - B^T lambda_{k+1}) (T 13).
  Eigen::Matrix<double, 8, 1> coef;
  coef << c.lambda, -next, 1.0, 0.0;
  linkAccelerations(c, coef, c.vdot.data());
}

void chainResponse(const Model& model, WorkspaceData& ws, int j, int column) {
  const int n = model.numLinks();
  LinkCache& reel = ws.links[j];
  // du = M^-1 e of the reel's tether (its h per unit lddot), kept in its column of the response
  // until the backward pass below writes the whole response there.
  auto du = reel.vdot_response.col(column);
  Eigen::Matrix<double, 8, 1> unit_e = Eigen::Matrix<double, 8, 1>::Zero();
  unit_e[7] = 1.0;
  linkAccelerations(reel, unit_e, du.data());
  // Forward: the joints' right-hand sides change from joint j on (eliminateJoint's sweep with
  // u changed at link j and gamma at joint j + 1: D'' at the tip gains T i lddot).
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    c.response_rhs.setZero();
    if (!model.hasJoint(k) || k < j) continue;
    if (k == j) c.response_rhs -= Vec3(du[0], du[1], du[2]);  // -A du
    if (k == j + 1 && model.hasChild(j)) c.response_rhs += reel.T.col(0) + reel.B * du;
    if (coupledToParent(model, k)) {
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
    const bool child = model.hasChild(k);
    if (!child) next.setZero();  // (the end of a part: nothing hangs from it)
    Vec3 dl = Vec3::Zero();
    if (model.hasJoint(k)) {
      dl = c.response_rhs;
      if (child) dl.noalias() -= c.off * next;
      c.schur_factor.solveInPlace<1>(dl.data());
    }
    // dvdot = Y dl - Z next (+ du at the reel's tether).
    Eigen::Matrix<double, 8, 1> coef;
    coef << dl, -next, 0.0, k == j ? 1.0 : 0.0;
    linkAccelerations(c, coef, c.vdot_response.col(column).data());
    c.lambda_response.col(column) = dl;
    next = dl;
  }
}

}  // namespace detail

void solveChain(const Model& model, Workspace& ws) {
  const int n = model.numLinks();
  bool definite = true;
  for (int k = 0; k < n; ++k) definite = detail::eliminateJoint(model, ws.data(), k) && definite;
  for (int k = n - 1; k >= 0; --k) detail::substituteJoint(model, ws.data(), k, definite);
  detail::solveTensionReels(model, ws);
}

}  // namespace tethys
