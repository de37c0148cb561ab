// The tether's elastic terms: the strain energy of eqs. (18)-(19), the structural damping of
// eqs. (20)-(21) and their generalized forces on the modal coordinates, for the polynomial
// (taut) model by contractions of the precomputed tensors A2, A3, A4 and for the tension-only
// model by quadrature (docs/theory.md 3.2, 3.4, 4.4).
#include <algorithm>
#include <cmath>
#include <limits>

#include "compile/compile.hpp"
#include "mechanics/tether_shape.hpp"

namespace tethys::detail {

namespace {

// The kernels of the polynomial model are templates on the numbers of modes (tether_shape.hpp):
// NX = -1 takes the sizes at run time, <1, 1> is the fixed-size path of one mode per direction.

// out[j] += scale sum_{k,m} A3[j,k,m] r1[k] r2[m]      (int U_j' b1 b2 dxi)
template <int NX, int NT, class V1, class V2>
void contractA3x(const ModalIntegrals& mi, const V1& r1, const V2& r2, double scale, double* out) {
  const ModalLayout L = TetherShape<NX, NT>::layout(mi);
  for (int j = 0; j < L.nx; ++j) {
    double s = 0.0;
    for (int k = 0; k < L.nt; ++k)
      for (int m = 0; m < L.nt; ++m) s += mi.a3[L.a3Index(j, k, m)] * r1[k] * r2[m];
    out[j] += scale * s;
  }
}
// out[k] += scale sum_{j,m} A3[j,k,m] p[j] r[m]        (int a b V_k' dxi), k < nout
template <int NX, int NT, class V>
void contractA3t(const ModalIntegrals& mi, const double* p, const V& r, int nout, double scale,
                 double* out) {
  const ModalLayout L = TetherShape<NX, NT>::layout(mi);
  for (int k = 0; k < nout; ++k) {
    double s = 0.0;
    for (int j = 0; j < L.nx; ++j)
      for (int m = 0; m < L.nt; ++m) s += mi.a3[L.a3Index(j, k, m)] * p[j] * r[m];
    out[k] += scale * s;
  }
}
// out[k] = sum A4[k,m,n,q] r1[m] r2[n] r3[q]
void contractA4(const ModalIntegrals& mi, const VecX& r1, const VecX& r2, const VecX& r3, int nout,
                double scale, double* out) {
  const int nt = mi.nt;
  for (int k = 0; k < nout; ++k) {
    double s = 0.0;
    for (int m = 0; m < nt; ++m) {
      if (r1[m] == 0.0) continue;
      for (int n = 0; n < nt; ++n) {
        const double rr = r1[m] * r2[n];
        if (rr == 0.0) continue;
        for (int q = 0; q < nt; ++q) s += mi.a4at(k, m, n, q) * rr * r3[q];
      }
    }
    out[k] += scale * s;
  }
}

// The quartic terms of the transverse strain energy come in pairs that share their first two
// indices: sum A4[k,m,n,q] (a_m b_n + c_m d_n) e_q. Contracting A4 once with the nt x nt matrix
// P = a b^T + c d^T gives Q (nt x nt, Q[k][q] = sum_mn A4[k,m,n,q] P[m][n]), from which each
// output direction is one product Q e: nt^4 + 2 nt^2 operations instead of 4 nt^4.
template <int NX, int NT, class V, class Square>
void pairA4(const ModalIntegrals& mi, const V& a, const V& b, const V& c, const V& d, Square& P,
            Square& Q) {
  const ModalLayout L = TetherShape<NX, NT>::layout(mi);
  const int nt = L.nt;
  P.noalias() = a * b.transpose();
  P.noalias() += c * d.transpose();
  Q.setZero();
  for (int k = 0; k < nt; ++k)
    for (int m = 0; m < nt; ++m)
      for (int n = 0; n < nt; ++n) {
        const double p = P(m, n);
        if (p == 0.0) continue;
        const double* row = mi.a4.data() + L.a4Index(k, m, n, 0);
        for (int q = 0; q < nt; ++q) Q(k, q) += row[q] * p;
      }
}
// out[k] += scale * sum_q Q[k][q] e[q] for k < nout.
template <class Square, class V>
void applyPair(const Square& Q, const V& e, int nout, double scale, double* out) {
  for (int k = 0; k < nout; ++k) out[k] += scale * Q.row(k).dot(e.transpose());
}

// Split delta (x, y, z blocks) into zero-padded vectors of length nt for the transverse parts.
template <int NX, int NT, class V>
void transverse(const ModalIntegrals& mi, const double* delta, V& y, V& z) {
  const ModalLayout L = TetherShape<NX, NT>::layout(mi);
  y.setZero();
  z.setZero();
  for (int j = 0; j < L.ny; ++j) y[j] = delta[L.modeY(j)];
  for (int j = 0; j < L.nz; ++j) z[j] = delta[L.modeZ(j)];
}

// The one contraction skeleton of the quartic strain energy's derivatives (eq. 19). For the
// x-part u of one vector and the transverse parts (r, s) of delta and (r2, s2) of a second
// vector (delta again for the strain gradient, deltadot for the damping force):
//   out_x = k[0] A2 u + k[1] (A3(., r, r2) + A3(., s, s2))
//   out_y = k[2] A3(u, ., r) + k[3] A4(., r r2^T + s s2^T) r,   out_z likewise with s.
// The scales k are what distinguish the two uses (strainGradient, dampingForce).
// If degree_dots is given, it receives whole . (each part of out): for the strain gradient
// (whole = delta) the parts of degree 1, 2 and 3 in delta, i.e. 2 V_2, 3 V_3 and 4 V_4 (Euler's
// theorem for the homogeneous terms of V_e). P, Q: nt x nt scratch.
template <int NX, int NT, class V, class Square>
void quarticGradient(const ModalIntegrals& mi, const double* whole, const V& r, const V& s,
                     const V& r2, const V& s2, const double k[4], Square& P, Square& Q, double* out,
                     Vec3* degree_dots = nullptr) {
  const ModalLayout L = TetherShape<NX, NT>::layout(mi);
  for (int i = 0; i < L.nf(); ++i) out[i] = 0.0;
  const double* u = whole;
  double* ox = out;
  double* oy = out + L.modeY(0);
  double* oz = out + L.modeZ(0);
  auto dot = [](const double* a, const double* b, int n) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += a[i] * b[i];
    return sum;
  };
  Vec3 dots = Vec3::Zero();
  for (int j = 0; j < L.nx; ++j) {
    double a2u = 0.0;
    for (int i = 0; i < L.nx; ++i) a2u += mi.a2(j, i) * u[i];
    ox[j] = k[0] * a2u;
  }
  if (degree_dots) dots[0] = dot(u, ox, L.nx);
  contractA3x<NX, NT>(mi, r, r2, k[1], ox);
  contractA3x<NX, NT>(mi, s, s2, k[1], ox);
  if (degree_dots) dots[1] = dot(u, ox, L.nx) - dots[0];
  if (L.ny + L.nz > 0) pairA4<NX, NT>(mi, r, r2, s, s2, P, Q);
  // The y and z parts: A3 (degree 2) then A4 (degree 3); u's entries there are r and s.
  auto transversePart = [&](int n_dir, double* o, const V& v) {
    if (n_dir == 0) return;
    contractA3t<NX, NT>(mi, u, v, n_dir, k[2], o);
    const double cubic = degree_dots ? dot(u + (o - ox), o, n_dir) : 0.0;
    applyPair(Q, v, n_dir, k[3], o);
    if (degree_dots) {
      const double all = dot(u + (o - ox), o, n_dir);
      dots[1] += cubic;
      dots[2] += all - cubic;
    }
  };
  transversePart(L.ny, oy, r);
  transversePart(L.nz, oz, s);
  if (degree_dots) *degree_dots = dots;
}

// d/d(delta) of V_e (eq. 19) with eps = a/l + (b^2 + c^2)/(2 l^2), into grad (nf).
template <int NX, int NT>
void strainGradient(const TetherModel& tm, TetherCache& tc, double* grad) {
  using Shape = TetherShape<NX, NT>;
  const ModalIntegrals& mi = tm.modal();
  const double l = tc.l, EA = tm.ea;
  auto r = Shape::transverseScratch(tc.work_t1), s = Shape::transverseScratch(tc.work_t2);
  auto P = Shape::transverseSquareScratch(tc.work_tt1);
  auto Q = Shape::transverseSquareScratch(tc.work_tt2);
  transverse<NX, NT>(mi, tc.delta.data(), r, s);
  const double k[4] = {EA / l, EA / (2 * l * l), EA / (l * l), EA / (2 * l * l * l)};
  Vec3 dots;
  quarticGradient<NX, NT>(mi, tc.delta.data(), r, s, r, s, k, P, Q, grad, &dots);
  tc.strain_energy_by_degree = Vec3(dots[0] / 2.0, dots[1] / 3.0, dots[2] / 4.0);
}

// Q_d = -dW/d(deltadot), W = EA eta/(2 omega) int eps_dot^2 dx with eps_dot at fixed l.
template <int NX, int NT>
void dampingForce(const TetherModel& tm, TetherCache& tc, double* q) {
  using Shape = TetherShape<NX, NT>;
  const ModalIntegrals& mi = tm.modal();
  const ModalLayout L = Shape::layout(mi);
  for (int i = 0; i < L.nf(); ++i) q[i] = 0.0;
  if (tm.damping == 0.0 || L.nf() == 0) return;
  const double l = tc.l;
  const double c = tm.ea * tm.damping / tetherDampingFrequency(tm, l);
  auto r = Shape::transverseScratch(tc.work_t1), s = Shape::transverseScratch(tc.work_t2);
  auto rd = Shape::transverseScratch(tc.work_t3), sd = Shape::transverseScratch(tc.work_t4);
  auto P = Shape::transverseSquareScratch(tc.work_tt1);
  auto Q = Shape::transverseSquareScratch(tc.work_tt2);
  transverse<NX, NT>(mi, tc.delta.data(), r, s);
  transverse<NX, NT>(mi, tc.deltadot.data(), rd, sd);
  const double k[4] = {-c / l, -c / (l * l), -c / (l * l), -c / (l * l * l)};
  quarticGradient<NX, NT>(mi, tc.deltadot.data(), r, s, rd, sd, k, P, Q, q);
}

// Strain of eq. (18) at the Gauss nodes: a/l + (b^2 + c^2)/(2 l^2), from delta (or its rates).
// (Column by column: with one to a few modes a general matrix-vector product costs more in its
// call than in its arithmetic.)
void nodeFields(const ModalIntegrals& mi, const VecX& d, VecX& a, VecX& b, VecX& c) {
  a.setZero();
  b.setZero();
  c.setZero();
  for (int j = 0; j < mi.nx; ++j) a += d[j] * mi.quad_ud.col(j);
  for (int j = 0; j < mi.ny; ++j) b += d[mi.modeY(j)] * mi.quad_vd.col(j);
  for (int j = 0; j < mi.nz; ++j) c += d[mi.modeZ(j)] * mi.quad_vd.col(j);
}

// Tension-only tether: V_e = EA/2 int max(eps, 0)^2 dx (C^1, so energy stays consistent) by
// Gauss quadrature; gradient into grad. Returns V_e.
double strainTensionOnly(const TetherModel& tm, TetherCache& tc, VecX* grad) {
  const ModalIntegrals& mi = tm.modal();
  const double l = tc.l, EA = tm.ea;
  nodeFields(mi, tc.delta, tc.q_a, tc.q_b, tc.q_c);
  double V = 0.0;
  if (grad) grad->setZero();
  for (int q = 0; q < tc.q_a.size(); ++q) {
    const double b = tc.q_b[q], c = tc.q_c[q];
    const double eps = axialStrain(tc.q_a[q], b, c, l);
    if (eps <= 0.0) continue;
    const double w = mi.quad_weight[q];
    V += 0.5 * EA * l * w * eps * eps;
    if (!grad) continue;
    for (int j = 0; j < mi.nx; ++j) (*grad)[mi.modeX(j)] += EA * w * eps * mi.quad_ud(q, j);
    for (int j = 0; j < mi.ny; ++j) (*grad)[mi.modeY(j)] += EA / l * w * eps * b * mi.quad_vd(q, j);
    for (int j = 0; j < mi.nz; ++j) (*grad)[mi.modeZ(j)] += EA / l * w * eps * c * mi.quad_vd(q, j);
  }
  return V;
}

// Tension-only damping: W = c/2 int_{eps > 0} eps_dot^2 dx; Q_d = -dW/d(deltadot). Returns W.
// strain_nodes_ready: tc.q_a, q_b, q_c already hold delta's node fields (strainTensionOnly ran).
double dampingTensionOnly(const TetherModel& tm, TetherCache& tc, VecX* q_out,
                          bool strain_nodes_ready = false) {
  const ModalIntegrals& mi = tm.modal();
  if (q_out) q_out->setZero();
  if (tm.damping == 0.0 || mi.nf() == 0) return 0.0;
  const double l = tc.l;
  const double cdamp = tm.ea * tm.damping / tetherDampingFrequency(tm, l);
  if (!strain_nodes_ready) nodeFields(mi, tc.delta, tc.q_a, tc.q_b, tc.q_c);
  nodeFields(mi, tc.deltadot, tc.q_ad, tc.q_bd, tc.q_cd);
  double W = 0.0;
  for (int q = 0; q < tc.q_a.size(); ++q) {
    const double b = tc.q_b[q], c = tc.q_c[q];
    const double eps = axialStrain(tc.q_a[q], b, c, l);
    if (eps <= 0.0) continue;
    const double w = mi.quad_weight[q];
    const double epsdot = axialStrainRate(b, c, tc.q_ad[q], tc.q_bd[q], tc.q_cd[q], l);
    W += 0.5 * cdamp * l * w * epsdot * epsdot;
    if (!q_out) continue;
    for (int j = 0; j < mi.nx; ++j) (*q_out)[mi.modeX(j)] -= cdamp * w * epsdot * mi.quad_ud(q, j);
    for (int j = 0; j < mi.ny; ++j)
      (*q_out)[mi.modeY(j)] -= cdamp / l * w * epsdot * b * mi.quad_vd(q, j);
    for (int j = 0; j < mi.nz; ++j)
      (*q_out)[mi.modeZ(j)] -= cdamp / l * w * epsdot * c * mi.quad_vd(q, j);
  }
  return W;
}

}  // namespace

void tetherElasticForces(const TetherModel& tm, TetherCache& tc) {
  if (tm.tension_only) {
    strainTensionOnly(tm, tc, &tc.strain_grad);
    dampingTensionOnly(tm, tc, &tc.damping_force, /*strain_nodes_ready=*/true);
  } else {
    dispatchTetherShape(tm.modal(), [&]<int NX, int NT>() {
      strainGradient<NX, NT>(tm, tc, tc.strain_grad.data());
      dampingForce<NX, NT>(tm, tc, tc.damping_force.data());
    });
  }
}

double tetherStrainEnergy(const TetherModel& tm, const TetherCache& tc) {
  if (tm.tension_only) {
    TetherCache scratch = tc;
    return strainTensionOnly(tm, scratch, nullptr);
  }
  return tetherStrainEnergyParts(tm, tc).sum();
}

Vec3 tetherStrainEnergyParts(const TetherModel& tm, const TetherCache& tc) {
  const ModalIntegrals& mi = tm.modal();
  // V_e is a sum of terms homogeneous of degree 2, 3, 4 in delta: evaluate each from its own
  // contraction (outputs only; allocation allowed here).
  const double l = tc.l, EA = tm.ea;
  VecX r(mi.nt), s(mi.nt);
  transverse<-1, -1>(mi, tc.delta.data(), r, s);
  const VecX px = tc.delta.head(mi.nx);
  double e2 = px.dot(mi.a2 * px) / l;
  VecX t3(mi.nx);
  t3.setZero();
  contractA3x<-1, -1>(mi, r, r, 1.0, t3.data());
  contractA3x<-1, -1>(mi, s, s, 1.0, t3.data());
  const double e3 = px.dot(t3) / (l * l);
  VecX q(mi.nt);
  q.setZero();
  contractA4(mi, r, r, r, mi.nt, 1.0, q.data());
  double b4 = r.dot(q);
  q.setZero();
  contractA4(mi, r, r, s, mi.nt, 1.0, q.data());
  double b2c2 = s.dot(q);
  q.setZero();
  contractA4(mi, s, s, s, mi.nt, 1.0, q.data());
  double c4 = s.dot(q);
  const double e4 = (b4 + 2.0 * b2c2 + c4) / (4.0 * l * l * l);
  return 0.5 * EA * Vec3(e2, e3, e4);
}

double strainEnergyLengthDerivative(const TetherModel& tm, const TetherCache& tc) {
  const ModalIntegrals& mi = tm.modal();
  LengthScratch& s = tc.length_scratch;
  const double l = tc.l, EA = tm.ea;
  if (tm.tension_only) {
    // V_e = EA/2 l int max(eps, 0)^2 dxi, eps = a/l + (b^2 + c^2)/(2 l^2) at fixed slopes:
    // dV_e/dl = EA/2 int [eps^2 + 2 l eps deps/dl] dxi over eps > 0, deps/dl = -(eps + e_t)/l
    // with e_t = (b^2 + c^2)/(2 l^2) the transverse part.
    nodeFields(mi, tc.delta, s.qa, s.qb, s.qc);
    double dV = 0.0;
    for (int q = 0; q < s.qa.size(); ++q) {
      const double b = s.qb[q], c = s.qc[q];
      const double eps = axialStrain(s.qa[q], b, c, l);
      if (eps <= 0.0) continue;
      const double e_t = 0.5 * (b * b + c * c) / (l * l);
      dV += 0.5 * EA * mi.quad_weight[q] * (eps * eps - 2.0 * eps * (eps + e_t));
    }
    return dV;
  }
  // V_e = V_2 + V_3 + V_4, V_n of degree n in delta and scaling as l^-(n-1); the strain
  // gradient of the link terms left each V_n (from Euler's theorem, quarticGradient).
  const Vec3& V = tc.strain_energy_by_degree;
  return -(V[0] + 2.0 * V[1] + 3.0 * V[2]) / l;
}

double tetherDissipation(const TetherModel& tm, const TetherCache& tc) {
  if (tm.damping == 0.0) return 0.0;
  TetherCache copy = tc;
  if (tm.tension_only) return dampingTensionOnly(tm, copy, nullptr);
  VecX q(tm.modal().nf());
  dampingForce<-1, -1>(tm, copy, q.data());
  return -0.5 * q.dot(tc.deltadot);  // W is quadratic in deltadot: Q_d . deltadot = -2 W
}

ElasticJacobian::ElasticJacobian(const ModalIntegrals& mi)
    : stiffness(MatX::Zero(mi.nf(), mi.nf())),
      damping(MatX::Zero(mi.nf(), mi.nf())),
      node_a(VecX::Zero(mi.quad_weight.size())),
      node_b(VecX::Zero(mi.quad_weight.size())),
      node_c(VecX::Zero(mi.quad_weight.size())),
      gradient(VecX::Zero(mi.nf())) {}

void tetherElasticJacobian(const TetherModel& tm, const VecX& delta, double l,
                           ElasticJacobian& jac) {
  const ModalIntegrals& mi = tm.modal();
  const int nq = static_cast<int>(mi.quad_weight.size());
  jac.stiffness.setZero();
  jac.damping.setZero();
  if (mi.nf() == 0) return;
  const VecX &a = jac.node_a, &b = jac.node_b, &c = jac.node_c;
  nodeFields(mi, delta, jac.node_a, jac.node_b, jac.node_c);
  // V_e = EA l / 2 int eps^2 dxi (T 58): d eps / d delta = g, d^2 eps / d delta^2 = H with
  // g = (U_j' / l, b V_j' / l^2, c V_j' / l^2) and H = V_j' V_k' / l^2 on each transverse block.
  const double c_damp = tm.damping > 0.0 ? tm.ea * tm.damping / tetherDampingFrequency(tm, l) : 0.0;
  VecX& g = jac.gradient;
  for (int q = 0; q < nq; ++q) {
    const double eps = axialStrain(a[q], b[q], c[q], l);
    if (tm.tension_only && eps <= 0.0) continue;  // a slack node carries nothing
    const double w = mi.quad_weight[q];
    for (int j = 0; j < mi.nx; ++j) g[mi.modeX(j)] = mi.quad_ud(q, j) / l;
    for (int j = 0; j < mi.ny; ++j) g[mi.modeY(j)] = b[q] * mi.quad_vd(q, j) / (l * l);
    for (int j = 0; j < mi.nz; ++j) g[mi.modeZ(j)] = c[q] * mi.quad_vd(q, j) / (l * l);
    jac.stiffness.noalias() += (tm.ea * l * w) * g * g.transpose();
    jac.damping.noalias() += (c_damp * l * w) * g * g.transpose();
    const double curvature = tm.ea * w * std::max(eps, 0.0) / l;  // EA l w eps / l^2
    for (int j = 0; j < mi.ny; ++j)
      for (int k = 0; k < mi.ny; ++k)
        jac.stiffness(mi.modeY(j), mi.modeY(k)) += curvature * mi.quad_vd(q, j) * mi.quad_vd(q, k);
    for (int j = 0; j < mi.nz; ++j)
      for (int k = 0; k < mi.nz; ++k)
        jac.stiffness(mi.modeZ(j), mi.modeZ(k)) += curvature * mi.quad_vd(q, j) * mi.quad_vd(q, k);
  }
}

double probeStrain(const ModalIntegrals& mi, const double* delta, double l, int i) {
  const Vec3 slope = mi.probeSlope(i, delta);
  return axialStrain(slope.x(), slope.y(), slope.z(), l);
}

double minProbeStrain(const ModalIntegrals& mi, const double* delta, double l, int* where) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < mi.numProbes(); ++i) {
    const double eps = probeStrain(mi, delta, l, i);
    if (eps < lowest) {
      lowest = eps;
      if (where) *where = i;
    }
  }
  return lowest;
}

double slackFraction(const ModalIntegrals& mi, const double* delta, double l) {
  double slack = 0.0;  // in probe intervals
  double a = probeStrain(mi, delta, l, 0);
  for (int i = 1; i < mi.numProbes(); ++i) {
    const double b = probeStrain(mi, delta, l, i);
    if (a <= 0.0 && b <= 0.0)
      slack += 1.0;
    else if (a <= 0.0)  // a zero at a / (a - b) of the interval: slack before it
      slack += a / (a - b);
    else if (b <= 0.0)  // and after it
      slack += b / (b - a);
    a = b;
  }
  return slack / ModalIntegrals::kProbeIntervals;
}

}  // namespace tethys::detail
