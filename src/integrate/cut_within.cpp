// A cut within a tether: each piece's coordinates from the tether's shape and motion
// (separation.hpp; docs/theory.md 7.4, T 73). At an event only: quadrature, small dense solves.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <vector>

#include "chain/passes.hpp"
#include "chain/rate_jumps.hpp"
#include "chain/workspace.hpp"
#include "integrate/separation.hpp"
#include "tethys/modal_integrals.hpp"

namespace tethys::detail {

namespace {

// Gauss-Legendre nodes per piece: exact for the products of the polynomial shapes (degree 19 at
// ten modes, rescaled) and to rounding for the sines' products at ten modes.
constexpr int kNodes = 64;

struct Quadrature {
  std::vector<double> nodes, weights;  // on [0, 1]
};
const Quadrature& pieceQuadrature() {
  static const Quadrature q = [] {
    Quadrature out;
    gaussLegendre01(kNodes, out.nodes, out.weights);
    return out;
  }();
  return q;
}

using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// The cut tether's material points as the model before the cut had them (relative to the
// chain's origin orbit, P axes), at xi of its length.
class OldTether {
 public:
  OldTether(const LinkCache& c, const ModalIntegrals& mi) : c_(c), mi_(mi) {}
  Vec3 position(double xi) const {
    mi_.basisAt(xi, basis_);
    return c_.D_rel + c_.T * (c_.tether.Cg * basis_);
  }
  Vec3 velocity(double xi) const {  // Ddot + T (omega x g + gdot), the flow ldot s included (T 3)
    mi_.basisAt(xi, basis_);
    const Vec3 g = c_.tether.Cg * basis_, gdot = c_.tether.Cgd * basis_;
    return c_.Ddot_rel + c_.T * (c_.omega_B.cross(g) + gdot);
  }
  const Mat3& frame() const { return c_.T; }
  double length() const { return c_.tether.l; }

 private:
  const LinkCache& c_;
  const ModalIntegrals& mi_;
  mutable VecX basis_;
};

// The mode shapes at xi, one column per modal coordinate (modeX, modeY, modeZ order): Phi.
Mat3N modeShapes(const ModalIntegrals& mi, double xi) {
  Mat3N phi = Mat3N::Zero(3, mi.nf());
  for (int j = 0; j < mi.nx; ++j) phi(0, mi.modeX(j)) = shapeU(j, xi);
  for (int j = 0; j < mi.ny; ++j) phi(1, mi.modeY(j)) = shapeV(j, xi);
  for (int j = 0; j < mi.nz; ++j) phi(2, mi.modeZ(j)) = shapeV(j, xi);
  return phi;
}

// One piece: the material of [a, b] (fractions of the old length), link `link` of the new model.
struct Piece {
  int link = 0;
  double a = 0.0, b = 1.0;
  Mat3 frame = Mat3::Identity();  // its new frame T (and chart: its angles are 0)
  double tip = 0.0;               // [m] its tip's distance from its root along the frame's x
};

// The piece's positions (T 73): its frame along the line from its root to its tip (the old
// frame turned the least way onto it), the angles 0 in the chart of that frame, the modes the
// least-squares fit of the old shape in the new frame with the tip where it was (the sum of the
// longitudinal modes is the tip's stretch) and, where the modes allow, its mass centre too. An
// inextensible piece (no longitudinal mode) keeps
// its tip where it was when a body hangs from it (its root slides along the line), its root
// otherwise.
void placePiece(const OldTether& old, const Model& after, const ReferenceOffset& offset, Piece& p,
                double* y) {
  const LinkModel& lm = after.links[p.link];
  const LinkLayout& L = lm.layout;
  const ModalIntegrals& mi = lm.tether.modal();
  const double l = (p.b - p.a) * old.length();
  const Vec3 ra = old.position(p.a), rb = old.position(p.b);
  const Vec3 line = (rb - ra).normalized();
  p.frame = Quat::FromTwoVectors(old.frame().col(0), line).toRotationMatrix() * old.frame();
  const bool free_root = L.hasRootState();
  const Vec3 root = mi.nx == 0 && free_root ? Vec3(rb - l * line) : ra;
  // The constraints: the tip's stretch (sum_j delta_x,j, as U_j(1) = 1), then the mean
  // displacement along each axis that has modes to spare for it (the piece's mass centre stays
  // where its material's was).
  const int nf = mi.nf();
  const bool mean[3] = {mi.nx >= 2, mi.ny >= 1, mi.nz >= 1};
  const int nc = (mi.nx > 0 ? 1 : 0) + mean[0] + mean[1] + mean[2];
  MatX kkt = MatX::Zero(nf + nc, nf + nc);
  VecX rhs = VecX::Zero(nf + nc);
  Mat3N phi_mean = Mat3N::Zero(3, nf);
  Vec3 d_mean = Vec3::Zero();
  const std::vector<double>&nodes = pieceQuadrature().nodes, &weights = pieceQuadrature().weights;
  for (int q = 0; q < kNodes; ++q) {
    const double s = nodes[q];
    const Vec3 d =
        p.frame.transpose() * (old.position(p.a + (p.b - p.a) * s) - root) - Vec3(s * l, 0.0, 0.0);
    const Mat3N phi = modeShapes(mi, s);
    kkt.topLeftCorner(nf, nf).noalias() += weights[q] * phi.transpose() * phi;
    rhs.head(nf).noalias() += weights[q] * phi.transpose() * d;
    phi_mean += weights[q] * phi;
    d_mean += weights[q] * d;
  }
  int row = nf;
  if (mi.nx > 0) {
    for (int j = 0; j < mi.nx; ++j) kkt(row, mi.modeX(j)) = kkt(mi.modeX(j), row) = 1.0;
    rhs[row++] = (p.frame.transpose() * (rb - root)).x() - l;
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!mean[axis]) continue;
    kkt.row(row).head(nf) = phi_mean.row(axis);
    kkt.col(row).head(nf) = phi_mean.row(axis).transpose();
    rhs[row++] = d_mean[axis];
  }
  const VecX delta = nf > 0 ? VecX(kkt.fullPivLu().solve(rhs).head(nf)) : VecX();
  p.tip = l;
  for (int j = 0; j < mi.nx; ++j) p.tip += delta[mi.modeX(j)];
  std::fill(L.attitude.of(y), L.attitude.of(y) + L.attitude.size, 0.0);
  std::copy(delta.data(), delta.data() + nf, L.modal.of(y));
  const Eigen::AngleAxisd chart(p.frame);
  Vec3::Map(L.chart.of(y)) = chart.angle() * chart.axis();
  if (free_root) Vec3::Map(L.root_position.of(y)) = root - offset.position;  // (its deviation)
}

// A first guess of the piece's velocities that the projection corrects: at rest on a root held
// by its joint; on a free root, the motion of its ends as they were (the tip body's velocity
// kept): the root's velocity, the line's turning (omega_B = (0, betadot, alphadot) at zero
// angles, T 6) and the first longitudinal mode's rate for the tip's.
void startPiece(const OldTether& old, const Model& after, const ReferenceOffset& offset,
                const Piece& p, double* y) {
  const LinkModel& lm = after.links[p.link];
  const LinkLayout& L = lm.layout;
  const ModalIntegrals& mi = lm.tether.modal();
  std::fill(L.angular_rate.of(y), L.angular_rate.of(y) + L.angular_rate.size, 0.0);
  std::fill(L.modal_rate.of(y), L.modal_rate.of(y) + L.modal_rate.size, 0.0);
  if (!L.hasRootState()) return;
  const Vec3 va = old.velocity(p.a), vb = old.velocity(p.b);
  const Vec3 w = p.frame.transpose() * (vb - va);  // the tip's relative to the root's
  double* rates = L.angular_rate.of(y);
  rates[0] = w.y() / p.tip;   // alphadot
  rates[1] = -w.z() / p.tip;  // betadot
  Vec3 root_velocity = va;
  if (mi.nx > 0)
    L.modal_rate.of(y)[mi.modeX(0)] = w.x();
  else
    root_velocity += p.frame.col(0) * w.x();  // (an inextensible piece: the tip's along it)
  Vec3::Map(L.root_velocity.of(y)) = root_velocity - offset.velocity;
}

// The piece's generalized impulse: rho int (dR/dq)^T (v_old - v) dx over it (T 73), with
// dR/dq = T [T^T, -[g]x E, Phi] (T 6), into its h.
void pieceImpulse(const OldTether& old, const Model& after, const Piece& p, LinkCache& c) {
  const LinkModel& lm = after.links[p.link];
  const ModalIntegrals& mi = lm.tether.modal();
  const TetherCache& tc = c.tether;
  const double mass = lm.tether.density * (p.b - p.a) * old.length();
  const std::vector<double>&nodes = pieceQuadrature().nodes, &weights = pieceQuadrature().weights;
  VecX basis;
  c.h.setZero();
  for (int q = 0; q < kNodes; ++q) {
    const double s = nodes[q];
    mi.basisAt(s, basis);
    const Vec3 g = tc.Cg * basis, gdot = tc.Cgd * basis;
    const Vec3 v = c.Ddot_rel + c.T * (c.omega_B.cross(g) + gdot);
    const Vec3 r = old.velocity(p.a + (p.b - p.a) * s) - v;
    const Vec3 r_B = c.T.transpose() * r;
    const double w = mass * weights[q];
    c.h.head<3>() += w * r;
    c.h.segment<2>(3) += w * tc.E.transpose() * g.cross(r_B);
    c.h.tail(mi.nf()).noalias() += w * modeShapes(mi, s).transpose() * r_B;
  }
}

}  // namespace

VecX cutWithinState(const Model& before, const Model& after, int k, double at_xi, double t,
                    const double* y) {
  VecX out = carriedState(before, after, t, y);
  Workspace old_ws(before);
  computePositions(before, old_ws, t, y);
  computeVelocities(before, old_ws, y);
  const OldTether old(old_ws.data().links[k], before.links[k].tether.modal());
  Piece pieces[2] = {{k, 0.0, at_xi}, {k + 1, at_xi, 1.0}};  // (root side, tip side)
  // (where the tip side's reference, which carriedState gave it, is)
  Workspace ws(after);
  beginEvaluation(after, ws, t, ProfileSide::kAfter, out.data());
  const ReferenceOffset offset = partReferenceOffset(after, ws.data(), k + 1);
  for (Piece& p : pieces) {
    placePiece(old, after, offset, p, out.data());
    startPiece(old, after, offset, p, out.data());
  }
  // The projection: M dv = J^T rho (v_old - v) on the pieces, everywhere else 0 (the guess is
  // the old motion there).
  computePositions(after, ws, t, out.data());
  computeVelocities(after, ws, out.data());
  computeLinkTerms(after, ws);
  for (LinkCache& c : ws.data().links) {
    c.h.setZero();
    c.gamma.setZero();
  }
  for (const Piece& p : pieces) pieceImpulse(old, after, p, ws.data().links[p.link]);
  applyImpulses(after, ws, out.data());
  return out;
}

}  // namespace tethys::detail
