#include "tethys/modal_integrals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tethys/limits.hpp"

namespace tethys {

void gaussLegendre01(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));  // initial guess of root i
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;  // Legendre recurrence
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) {
        p0 = 1.0;
        p1 = x;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        const double dpf = n * (x * p1 - p0) / (x * x - 1.0);
        nodes[i] = 0.5 * (1.0 - x);
        weights[i] = 1.0 / ((1.0 - x * x) * dpf * dpf);  // 2/((1-x^2)P'^2) times 1/2
        break;
      }
    }
  }
}

namespace {

// Legendre polynomial P_n and its first two derivatives at x (Bonnet's recurrence and its
// derivatives: P_{k+1}' = P_{k-1}' + (2k + 1) P_k, P_{k+1}'' = P_{k-1}'' + (2k + 1) P_k').
struct LegendreValue {
  double p, dp, ddp;
};
LegendreValue legendre(int n, double x) {
  double p0 = 1.0, p1 = x, d0 = 0.0, d1 = 1.0, dd0 = 0.0, dd1 = 0.0;
  if (n == 0) return {p0, d0, dd0};
  for (int k = 1; k < n; ++k) {
    const double p2 = ((2.0 * k + 1.0) * x * p1 - k * p0) / (k + 1.0);
    const double d2 = d0 + (2.0 * k + 1.0) * p1;
    const double dd2 = dd0 + (2.0 * k + 1.0) * d1;
    p0 = p1, p1 = p2, d0 = d1, d1 = d2, dd0 = dd1, dd1 = dd2;
  }
  return {p1, d1, dd1};
}

}  // namespace

// U_{j+1} = P_{2j+1}(xi): the odd Legendre polynomials (docs/theory.md 2.2).
double shapeU(int j, double xi) {
  return legendre(2 * j + 1, xi).p;
}
double shapeUd(int j, double xi) {
  return legendre(2 * j + 1, xi).dp;
}
static double shapeUdd(int j, double xi) {
  return legendre(2 * j + 1, xi).ddp;
}
double shapeV(int j, double xi) {
  return std::sqrt(2.0) * std::sin((j + 1) * kPi * xi);
}
double shapeVd(int j, double xi) {
  return std::sqrt(2.0) * (j + 1) * kPi * std::cos((j + 1) * kPi * xi);
}
static double shapeVdd(int j, double xi) {
  const double w = (j + 1) * kPi;
  return -std::sqrt(2.0) * w * w * std::sin(w * xi);
}

ModalIntegrals computeModalIntegrals(int nx, int ny, int nz, int environment_nodes) {
  ModalIntegrals mi;
  static_cast<ModalLayout&>(mi) = ModalLayout(nx, ny, nz);
  const int nt = mi.nt;
  // The polynomial integrands have degree at most 2 (2 nx - 1) + 2 (exact with 2 nx + 1 nodes);
  // the trigonometric ones have frequencies up to 4 nt pi. 40 + 8 max(nx, nt) nodes integrate
  // both to rounding error (checked for 10 modes: the transverse Gram block is the identity to
  // 1e-15, modal_integrals_test).
  const int nq = 40 + 8 * std::max(nx, nt);
  std::vector<double> xs, ws;
  gaussLegendre01(nq, xs, ws);

  mi.gram = MatX::Zero(mi.nb, mi.nb);
  mi.mean = VecX::Zero(mi.nb);
  mi.a2 = MatX::Zero(nx, nx);
  mi.a3.assign(static_cast<size_t>(nx) * nt * nt, 0.0);
  mi.a4.assign(static_cast<size_t>(nt) * nt * nt * nt, 0.0);
  VecX b(mi.nb), ud(nx), vd(nt);
  mi.quad_weight = VecX::Zero(nq);
  mi.quad_ud = MatX::Zero(nq, nx);
  mi.quad_vd = MatX::Zero(nq, nt);
  const int ne = environment_nodes > 0 ? environment_nodes : 4 + 2 * std::max(nx, nt);
  if (ne > limits::kMaxEnvironmentNodes)  // (a tether's field holds that many, TetherField)
    throw std::invalid_argument("computeModalIntegrals: " + std::to_string(ne) +
                                " environment nodes, more than " +
                                std::to_string(limits::kMaxEnvironmentNodes));
  std::vector<double> env_x, env_w;
  gaussLegendre01(ne, env_x, env_w);
  mi.env_xi = Eigen::Map<const VecX>(env_x.data(), ne);
  mi.env_weight = Eigen::Map<const VecX>(env_w.data(), ne);
  mi.env_u = MatX::Zero(ne, nx);
  mi.env_ud = MatX::Zero(ne, nx);
  mi.env_v = MatX::Zero(ne, nt);
  mi.env_vd = MatX::Zero(ne, nt);
  for (int e = 0; e < ne; ++e) {
    for (int j = 0; j < nx; ++j) {
      mi.env_u(e, j) = shapeU(j, env_x[e]);
      mi.env_ud(e, j) = shapeUd(j, env_x[e]);
    }
    for (int j = 0; j < nt; ++j) {
      mi.env_v(e, j) = shapeV(j, env_x[e]);
      mi.env_vd(e, j) = shapeVd(j, env_x[e]);
    }
  }
  mi.probe_ud = MatX::Zero(mi.numProbes(), nx);
  mi.probe_vd = MatX::Zero(mi.numProbes(), nt);
  for (int i = 0; i < mi.numProbes(); ++i) {
    for (int j = 0; j < nx; ++j) mi.probe_ud(i, j) = shapeUd(j, mi.probeXi(i));
    for (int j = 0; j < nt; ++j) mi.probe_vd(i, j) = shapeVd(j, mi.probeXi(i));
  }

  mi.env_basis = MatX::Zero(ne, mi.nb);
  for (int e = 0; e < ne; ++e) {
    mi.basisAt(env_x[e], b);
    mi.env_basis.row(e) = b.transpose();
  }
  for (int q = 0; q < nq; ++q) {
    const double xi = xs[q], w = ws[q];
    mi.basisAt(xi, b);
    for (int j = 0; j < nx; ++j) ud(j) = shapeUd(j, xi);
    for (int j = 0; j < nt; ++j) vd(j) = shapeVd(j, xi);
    mi.quad_weight[q] = w;
    // (A row of a matrix without columns would be an offset from its null data pointer.)
    if (nx > 0) mi.quad_ud.row(q) = ud.transpose();
    if (nt > 0) mi.quad_vd.row(q) = vd.transpose();
    mi.gram.noalias() += w * b * b.transpose();
    mi.mean += w * b;
    mi.a2.noalias() += w * ud * ud.transpose();
    for (int j = 0; j < nx; ++j)
      for (int k = 0; k < nt; ++k)
        for (int m = 0; m < nt; ++m) mi.a3[mi.a3Index(j, k, m)] += w * ud(j) * vd(k) * vd(m);
    for (int j = 0; j < nt; ++j)
      for (int k = 0; k < nt; ++k)
        for (int m = 0; m < nt; ++m)
          for (int n = 0; n < nt; ++n)
            mi.a4[mi.a4Index(j, k, m, n)] += w * vd(j) * vd(k) * vd(m) * vd(n);
  }
  return mi;
}

void ModalIntegrals::basisAt(double xi, VecX& out) const {
  const double om = 1.0 - xi;
  out.resize(nb);
  out(kOne) = 1.0;
  out(kXi) = xi;
  for (int j = 0; j < nx; ++j) {
    out(u(j)) = shapeU(j, xi);
    out(ud(j)) = om * shapeUd(j, xi);
    out(udd(j)) = om * om * shapeUdd(j, xi);
  }
  for (int j = 0; j < nt; ++j) {
    out(v(j)) = shapeV(j, xi);
    out(vd(j)) = om * shapeVd(j, xi);
    out(vdd(j)) = om * om * shapeVdd(j, xi);
  }
}

Vec3 ModalIntegrals::slopeAt(double xi, const double* delta) const {
  Vec3 slope = Vec3::Zero();
  for (int j = 0; j < nx; ++j) slope.x() += shapeUd(j, xi) * delta[modeX(j)];
  for (int j = 0; j < ny; ++j) slope.y() += shapeVd(j, xi) * delta[modeY(j)];
  for (int j = 0; j < nz; ++j) slope.z() += shapeVd(j, xi) * delta[modeZ(j)];
  return slope;
}

}  // namespace tethys
