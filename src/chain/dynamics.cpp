// The order-N pipeline. Links are free bodies; the chain enters only through the joint forces
// (multipliers) lambda_k, found from a block-tridiagonal system (eqs. 49-52; DESIGN.md point 2).
#include <algorithm>
#include <cmath>
#include <limits>

#include "../mechanics/links.hpp"
#include "tethys/dynamics.hpp"

namespace tethys {

Workspace::Workspace(const Model& model) : links(model.links.size()), loads(model.links.size()) {
  for (size_t k = 0; k < model.links.size(); ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = links[k];
    const int nv = lm.nv;
    c.v = VecX::Zero(nv);
    c.M = MatX::Zero(nv, nv);
    // Size the factorizations once (LLT(n) leaves its status uninitialised: compute instead).
    c.llt.compute(MatX::Identity(nv, nv));
    c.h = VecX::Zero(nv);
    c.B = MatX::Zero(3, nv);
    c.solved.setZero(nv, 8);
    c.BZ.setZero();
    c.vdot = VecX::Zero(nv);
    c.S_B.setZero();
    c.Sdot_B.setZero();
    c.J_B.setZero();
    c.Jdot_B.setZero();
    c.Pi_B.setZero();
    c.off.setZero();
    if (lm.isTether()) {
      const ModalIntegrals& mi = lm.tether.modal;
      TetherCache& tc = c.tether;
      const int nf = mi.nf(), nb = mi.nb, nt = mi.nt;
      tc.delta = VecX::Zero(nf);
      tc.deltadot = VecX::Zero(nf);
      tc.Cg = MatX::Zero(3, nb);
      tc.Cgd = MatX::Zero(3, nb);
      tc.Cgdd = MatX::Zero(3, nb);
      tc.Cf = MatX::Zero(3, nb);
      tc.GCgT = MatX::Zero(nb, 3);
      tc.GCfT = MatX::Zero(nb, 3);
      tc.fmodal = VecX::Zero(nf);
      tc.strain_grad = VecX::Zero(nf);
      tc.damping_force = VecX::Zero(nf);
      tc.work_t1 = VecX::Zero(nt);
      tc.work_t2 = VecX::Zero(nt);
      tc.work_t3 = VecX::Zero(nt);
      tc.work_t4 = VecX::Zero(nt);
      const int nq = static_cast<int>(mi.quad_weight.size());
      for (VecX* v : {&tc.q_a, &tc.q_b, &tc.q_c, &tc.q_ad, &tc.q_bd, &tc.q_cd}) *v = VecX::Zero(nq);
      tc.E.setZero();
      tc.omegadot_bias_B.setZero();
    }
  }
}

void computePositions(const Model& model, Workspace& ws, double t, const double* y) {
  ws.t = t;
  ws.left_limit = t >= ws.segment_end - 1e-12 * std::max(1.0, std::abs(ws.segment_end));
  const int n = model.numLinks();
  // The reference Kepler orbit: the pinned link follows it; a free first link is integrated as
  // its deviation from it (Encke), so that rounding in a 7000 km position does not accumulate.
  ws.orbit_state = model.orbit.at(t);
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = ws.links[k];
    const double* pos = y + lm.pos_offset;
    // Positions are chained relative to the reference orbit (no 7000 km terms in the sums).
    if (k == 0) {
      c.D_rel = model.pinned() ? Vec3::Zero() : Vec3(pos[0], pos[1], pos[2]);
      if (!model.pinned()) pos += 3;
    } else {
      const LinkCache& parent = ws.links[k - 1];
      c.D_rel.noalias() = parent.D_rel + parent.T * parent.p_B;  // eq. (26)
    }
    c.D = ws.orbit_state.r + c.D_rel;
    if (lm.isTether()) {
      const ProfileSample ls = lm.tether.length(t, ws.left_limit);
      c.tether.l = ls.value;
      c.tether.ldot = ls.rate;
      c.tether.lddot = ls.accel;
      detail::tetherPositionFields(lm.tether, c, pos);
    } else {
      const Quat q(pos[0], pos[1], pos[2], pos[3]);
      c.T = q.normalized().toRotationMatrix();
      detail::rigidMassProperties(model, k, ws, c);
      if (k + 1 < n) {
        // Attachment of the next link on this body, eq. (26) d_{k+1}(t), body axes.
        model.links[k + 1].attachment.evaluate(t, c.p_B, c.pdot_B, c.pddot_presc_B, ws.left_limit);
      } else {
        c.p_B.setZero();
        c.pdot_B.setZero();
        c.pddot_presc_B.setZero();
      }
    }
  }
}

void computeVelocities(const Model& model, Workspace& ws, const double* y) {
  const double* vel = y + model.npos;
  const int n = model.numLinks();
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = ws.links[k];
    const double* v = vel + lm.vel_offset;
    if (k == 0) {
      c.Ddot_rel = model.pinned() ? Vec3::Zero() : Vec3(v[0], v[1], v[2]);
      if (!model.pinned()) v += 3;
    } else {
      // Eq. (34): velocity of the joint = velocity of the parent's attachment point.
      const LinkCache& parent = ws.links[k - 1];
      c.Ddot_rel.noalias() =
          parent.Ddot_rel + parent.T * (parent.omega_B.cross(parent.p_B) + parent.pdot_B);
    }
    c.Ddot = ws.orbit_state.v + c.Ddot_rel;
    c.v.head<3>() = c.Ddot;
    if (lm.isTether()) {
      detail::tetherVelocityFields(lm.tether, c, v);
      for (int i = 0; i < lm.nv - 3; ++i) c.v[3 + i] = v[i];
    } else {
      c.omega_B = Vec3(v[0], v[1], v[2]);
      c.v.tail<3>() = c.omega_B;
    }
  }
}

void computeLinkTerms(const Model& model, Workspace& ws) {
  const int n = model.numLinks();
  if (ws.load_function) {
    for (auto& l : ws.loads) l.clear();
    ws.load_function(ws.t, model, ws, ws.loads);
  }
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    if (model.links[k].isTether())
      detail::tetherLinkTerms(model, k, c, ws.loads[k]);
    else
      detail::rigidLinkTerms(model, k, c, ws.loads[k]);
    // Acceleration bias of the joint at this link's root: D_k'' = B_{k-1} v_{k-1}' + gamma_k.
    if (k == 0) {
      c.gamma = model.pinned() ? ws.orbit_state.a : Vec3::Zero();
    } else {
      const LinkCache& p = ws.links[k - 1];
      const Vec3 wdot_bias =
          model.links[k - 1].isTether() ? p.tether.omegadot_bias_B : Vec3::Zero();
      const Vec3& w = p.omega_B;
      c.gamma.noalias() = p.T * (wdot_bias.cross(p.p_B) + w.cross(w.cross(p.p_B)) +
                                 2.0 * w.cross(p.pdot_B) + p.pddot_presc_B);
    }
  }
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fills c.solved with [A^T, B^T, h, 0], A = [I 0] (the joint at the root acts on Ddot).
void loadLinkRhs(LinkCache& c) {
  const int nv = static_cast<int>(c.h.size());
  for (int i = 0; i < nv; ++i) {
    double* row = c.solved.row(i).data();
    for (int j = 0; j < 3; ++j) row[j] = i == j ? 1.0 : 0.0;
    for (int j = 0; j < 3; ++j) row[3 + j] = c.B(j, i);
    row[6] = c.h[i];
    row[7] = 0.0;
  }
}

// [Y, Z, u] = M^-1 [A^T, B^T, h] and the products B Z, B u that the sweep needs, with the link's
// size known at compile time (small_cholesky.hpp).
template <int NV>
void solveLinkFixed(LinkCache& c) {
  SmallCholesky<NV> factor;
  if (!factor.factor(c.M.data())) {
    c.solved.setConstant(kNaN);  // not positive definite: caught as a non-finite derivative
    c.BZ.setConstant(kNaN);
    return;
  }
  loadLinkRhs(c);
  factor.template solveInPlace<8>(c.solved.data());
  const Eigen::Map<const Eigen::Matrix<double, NV, 8, Eigen::RowMajor>> X(c.solved.data());
  const Eigen::Map<const Eigen::Matrix<double, 3, NV>> B(c.B.data());
  const Eigen::Matrix<double, 3, 4> BZu = B * X.template middleCols<4>(3);
  c.BZ = BZu.leftCols<3>();
  c.Bu = BZu.col(3);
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
  c.BZ = BZu.leftCols<3>();
  c.Bu = BZu.col(3);
}

// The sizes of the shipped link types: a rigid body (6), and a tether with 1, 2 or 3 modes per
// direction (5 + 3 n); other sizes take Eigen's dynamic-size solver.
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
      return solveLinkDynamic(c);
  }
}

Vec3 solve3(const SmallCholesky<3>& f, const Vec3& b) {
  Vec3 x = b;
  f.solveInPlace<1>(x.data());
  return x;
}

}  // namespace

void solveChain(const Model& model, Workspace& ws) {
  const int n = model.numLinks();
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    solveLink(c);  // c.solved = [Y, Z, u, 0], c.BZ, c.Bu
    c.lambda.setZero();
  }
  const int first = model.pinned() ? 0 : 1;
  if (first < n) {
    // Block-tridiagonal system P^T M^-1 P lambda = rhs in the joint forces (eq. 51), solved by a
    // block Cholesky (Thomas) sweep: forward elimination, then back substitution.
    bool definite = true;
    for (int k = first; k < n; ++k) {
      LinkCache& c = ws.links[k];
      Mat3 diag = c.solved.topLeftCorner<3, 3>();    // A Y
      c.rhs = c.gamma - c.solved.block<3, 1>(0, 6);  // gamma - A u
      if (k >= 1) {
        const LinkCache& p = ws.links[k - 1];
        diag += p.BZ;  // B_{k-1} Z_{k-1}
        c.rhs += p.Bu;
      }
      if (k + 1 < n) c.off = -c.solved.block<3, 3>(0, 3);  // -A Z: couples joint k with k + 1
      if (k > first) {
        const LinkCache& p = ws.links[k - 1];
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> X = p.off;
        p.schur_factor.solveInPlace<3>(X.data());  // S_{k-1}^-1 off_{k-1}
        diag.noalias() -= p.off.transpose() * X;
        c.rhs.noalias() -= X.transpose() * p.rhs;
      }
      definite = c.schur_factor.factor(diag.data()) && definite;
    }
    for (int k = n - 1; k >= first; --k) {
      LinkCache& c = ws.links[k];
      Vec3 r = c.rhs;
      if (k + 1 < n) r.noalias() -= c.off * ws.links[k + 1].lambda;
      c.lambda = definite ? solve3(c.schur_factor, r) : Vec3::Constant(kNaN);
    }
  }
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    // vdot = u + Y lambda_k - Z lambda_{k+1}: one dot product per row of [Y, Z, u, 0].
    Eigen::Matrix<double, 8, 1> coef;
    const Vec3 next = k + 1 < n ? Vec3(-ws.links[k + 1].lambda) : Vec3::Zero();
    coef << c.lambda, next, 1.0, 0.0;
    for (int i = 0; i < c.vdot.size(); ++i) c.vdot[i] = c.solved.row(i).dot(coef.transpose());
  }
}

bool applyRateJumps(const Model& model, Workspace& ws, double t, double* y) {
  const int n = model.numLinks();
  bool any = false;
  for (const LinkModel& lm : model.links)
    if (lm.isTether() && lm.tether.length.rateJump(t) != 0.0) any = true;
  if (!any) return false;
  // The state before the jump: the profiles as limits from before t.
  const double segment_end = ws.segment_end;
  ws.segment_end = t;
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);  // M and B (h and gamma are replaced below)
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    LinkCache& c = ws.links[k];
    c.h.setZero();
    c.gamma.setZero();
    if (k > 0 && model.links[k - 1].isTether()) {  // the tip moves with ldot: T i dldot
      const LinkCache& p = ws.links[k - 1];
      c.gamma = p.T.col(0) * model.links[k - 1].tether.length.rateJump(t);
    }
    if (!lm.isTether()) continue;
    const double dl = lm.tether.length.rateJump(t);
    if (dl == 0.0) continue;
    // The link's momentum changes by m int (dR/dq)^T T s dxi dldot at fixed velocities.
    const ModalIntegrals& mi = lm.tether.modal;
    const TetherCache& tc = c.tether;
    const int nx = mi.nx, ny = mi.ny, nz = mi.nz;
    MatX Cs;
    detail::materialLengthField(mi, tc, Cs);
    const MatX GCsT = mi.gram * Cs.transpose();
    const Mat3 X = tc.Cg * GCsT;  // int g s^T
    const Vec3 gxs = detail::crossOfOuter(X);
    c.h.head<3>() = -c.m * dl * (c.T * (Cs * mi.mean));
    c.h.segment<2>(3) = -c.m * dl * (tc.E.transpose() * gxs);
    for (int j = 0; j < nx; ++j) c.h[5 + j] = -c.m * dl * GCsT(mi.u(j), 0);
    for (int j = 0; j < ny; ++j) c.h[5 + nx + j] = -c.m * dl * GCsT(mi.v(j), 1);
    for (int j = 0; j < nz; ++j) c.h[5 + nx + ny + j] = -c.m * dl * GCsT(mi.v(j), 2);
  }
  solveChain(model, ws);  // vdot now holds the velocity jumps
  ws.segment_end = segment_end;
  double* vel = y + model.npos;
  for (int k = 0; k < n; ++k) {
    const LinkModel& lm = model.links[k];
    const VecX& dv = ws.links[k].vdot;
    double* v = vel + lm.vel_offset;
    int from = 3;
    if (k == 0 && !model.pinned()) from = 0;  // a free first link's Ddot is a state
    for (int i = from; i < lm.nv; ++i) v[i - from] += dv[i];
  }
  return true;
}

bool evaluateDerivative(const Model& model, Workspace& ws, double t, const double* y,
                        double* ydot) {
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);
  solveChain(model, ws);
  const double* vel = y + model.npos;
  double* veldot = ydot + model.npos;
  bool finite = true;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkCache& c = ws.links[k];
    const double* pos = y + lm.pos_offset;
    const double* v = vel + lm.vel_offset;
    double* pd = ydot + lm.pos_offset;
    double* vd = veldot + lm.vel_offset;
    if (k == 0 && !model.pinned()) {
      for (int i = 0; i < 3; ++i) {
        pd[i] = v[i];
        vd[i] = c.vdot[i] - ws.orbit_state.a[i];  // Encke: deviation from the reference orbit
      }
      pos += 3;
      pd += 3;
      v += 3;
      vd += 3;
    }
    if (lm.isTether()) {
      for (int i = 0; i < lm.nv - 3; ++i) {
        pd[i] = v[i];
        vd[i] = c.vdot[3 + i];
      }
    } else {
      // Quaternion kinematics qdot = 1/2 q (x) (0, omega_B).
      const double qw = pos[0], qx = pos[1], qy = pos[2], qz = pos[3];
      const double wx = v[0], wy = v[1], wz = v[2];
      pd[0] = 0.5 * (-qx * wx - qy * wy - qz * wz);
      pd[1] = 0.5 * (qw * wx + qy * wz - qz * wy);
      pd[2] = 0.5 * (qw * wy + qz * wx - qx * wz);
      pd[3] = 0.5 * (qw * wz + qx * wy - qy * wx);
      for (int i = 0; i < 3; ++i) vd[i] = c.vdot[3 + i];
    }
  }
  for (int i = 0; i < model.stateSize(); ++i)
    if (!std::isfinite(ydot[i])) finite = false;
  return finite;
}

}  // namespace tethys
