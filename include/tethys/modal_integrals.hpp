// Modal integrals of one tether, computed once per model (docs/theory.md 2.2).
//
// The admissible functions depend on x only through xi = x/l:
//   U_j(xi) = P_{2j-1}(xi)            (longitudinal, j = 1..n_x: odd Legendre polynomials)
//   V_j(xi) = sqrt(2) sin(j pi xi)    (in-plane and out-of-plane, j = 1..n_t; eq. 4)
// The U_j span the paper's xi^(2j-1) of eq. (3) (the same Ritz subspace, U_1 = xi), but are
// orthogonal on [0, 1] with U_j(0) = 0 and U_j(1) = 1: the monomials are nearly dependent beyond
// three (cond(M) 4e9 at four), these stay well-conditioned to the limit of 10 (docs/theory.md 2.2).
// Every field along the tether that enters the equations of motion (position g, material
// velocity gdot, acceleration bias, force density) is a linear combination of the basis
//   {1, xi, U_j, (1-xi) U_j', (1-xi)^2 U_j'', V_j, (1-xi) V_j', (1-xi)^2 V_j''}
// with state-dependent coefficients, so all integrals over the tether reduce to the Gram matrix
// G_ab = int_0^1 B_a B_b dxi of this basis. The strain energy of eqs. (18)-(19) is a quartic in
// delta whose coefficients are the tensors A2, A3, A4 of the mode-shape derivatives.
#pragma once

#include <vector>

#include "tethys/types.hpp"

namespace tethys {

/// What depends on the numbers of modes alone: the basis indices and the order of the modal
/// coordinates. The one place that knows both orders. constexpr, so that a layout fixed at compile
/// time (one mode per direction: the tether kernels' fixed-size path,
/// src/mechanics/tether_shape.hpp) folds into the code that uses it.
struct ModalLayout {
  int nx = 0, ny = 0, nz = 0;  // modes per direction
  int nt = 0;                  // max(ny, nz): transverse shapes in the basis
  int nb = 0;                  // basis size, 2 + 3 nx + 3 nt
  constexpr ModalLayout() = default;
  constexpr ModalLayout(int nx_, int ny_, int nz_)
      : nx(nx_), ny(ny_), nz(nz_), nt(ny_ > nz_ ? ny_ : nz_), nb(2 + 3 * nx_ + 3 * nt) {}

  // Basis indices.
  static constexpr int kOne = 0, kXi = 1;
  constexpr int u(int j) const { return 2 + j; }
  constexpr int ud(int j) const { return 2 + nx + j; }
  constexpr int udd(int j) const { return 2 + 2 * nx + j; }
  constexpr int v(int j) const { return 2 + 3 * nx + j; }
  constexpr int vd(int j) const { return 2 + 3 * nx + nt + j; }
  constexpr int vdd(int j) const { return 2 + 3 * nx + 2 * nt + j; }
  constexpr int nf() const { return nx + ny + nz; }
  // Modal coordinates: the index in delta of the j-th longitudinal (x), in-plane (y) and
  // out-of-plane (z) mode (j from 0).
  constexpr int modeX(int j) const { return j; }
  constexpr int modeY(int j) const { return nx + j; }
  constexpr int modeZ(int j) const { return nx + ny + j; }
  // Entries of the strain tensors A3 (nx x nt x nt) and A4 (nt^4), row-major.
  constexpr int a3Index(int j, int k, int m) const { return (j * nt + k) * nt + m; }
  constexpr int a4Index(int j, int k, int m, int n) const {
    return ((j * nt + k) * nt + m) * nt + n;
  }
};

struct ModalIntegrals : ModalLayout {
  MatX gram;               // G (nb x nb)
  VecX mean;               // int_0^1 B_a dxi (nb)
  MatX a2;                 // int U_j' U_k' dxi (nx x nx)
  std::vector<double> a3;  // int U_j' V_k' V_m' dxi, at a3Index(j, k, m)
  std::vector<double> a4;  // int V_j' V_k' V_m' V_n' dxi, at a4Index(j, k, m, n)
  // Gauss nodes with the mode-shape derivatives there: the tension-only (slack) model needs
  // max(eps, 0) pointwise, which is not a polynomial (the one quadrature in the hot path).
  VecX quad_weight;       // nq
  MatX quad_ud, quad_vd;  // nq x nx, nq x nt: U_j'(xi_q), V_j'(xi_q)
  // The environment's Gauss nodes (theory.md 11.3, T 35): the distributed forces of gravity's
  // zonal terms, drag and the Lorentz force are integrated over them (few: they are evaluated
  // at every node in every evaluation).
  VecX env_xi, env_weight;  // ne
  MatX env_u, env_v;        // ne x nx, ne x nt: U_j(xi_e), V_j(xi_e)
  MatX env_ud, env_vd;      // ne x nx, ne x nt: U_j'(xi_e), V_j'(xi_e)
  MatX env_basis;           // ne x nb: the basis functions B_b(xi_e) (fields' values there)
  int numEnvironmentNodes() const { return static_cast<int>(env_xi.size()); }
  // Probe points along the tether, xi_i = i / kProbeIntervals (both ends included): the one set
  // on which the slack stop, the outputs' minimum strain and the end tangents are evaluated.
  static constexpr int kProbeIntervals = 64;
  MatX probe_ud, probe_vd;  // numProbes() x nx, numProbes() x nt: U_j'(xi_i), V_j'(xi_i)
  int numProbes() const { return kProbeIntervals + 1; }
  static double probeXi(int i) { return static_cast<double>(i) / kProbeIntervals; }
  /// Phi'(xi_i) delta: the xi-slope (a, b, c) of the deflection at probe i, delta in modeX/Y/Z
  /// order (inline: the link terms take it at the root in every evaluation).
  Vec3 probeSlope(int i, const double* delta) const {
    Vec3 slope = Vec3::Zero();
    for (int j = 0; j < nx; ++j) slope.x() += probe_ud(i, j) * delta[modeX(j)];
    for (int j = 0; j < ny; ++j) slope.y() += probe_vd(i, j) * delta[modeY(j)];
    for (int j = 0; j < nz; ++j) slope.z() += probe_vd(i, j) * delta[modeZ(j)];
    return slope;
  }
  /// The same slope at any xi in [0, 1], from the shape functions (outputs, not the hot path).
  Vec3 slopeAt(double xi, const double* delta) const;
  /// The basis functions B_b(xi) (nb, in the order of the basis indices below): a field with
  /// coefficients C (3 x nb) is C B(xi) there, e.g. the material point g(xi) = Cg B(xi).
  void basisAt(double xi, VecX& out) const;

  double a3at(int j, int k, int m) const { return a3[a3Index(j, k, m)]; }
  double a4at(int j, int k, int m, int n) const { return a4[a4Index(j, k, m, n)]; }
};

/// Builds the integrals by Gauss-Legendre quadrature in xi with enough nodes to be exact for the
/// polynomial part and accurate to rounding for the trigonometric part.
/// environment_nodes: the number of environment nodes (0 picks 4 + 2 max(nx, nt): exact for
/// polynomial integrands of degree 7 + 4 max(nx, nt), and near rounding for the smooth fields
/// of the environment over a tether much shorter than their scales).
ModalIntegrals computeModalIntegrals(int nx, int ny, int nz, int environment_nodes = 0);

/// Mode shapes and their xi-derivatives at one point (for outputs, not the hot path).
double shapeU(int j, double xi);   // U_{j+1}
double shapeUd(int j, double xi);  // dU/dxi
double shapeV(int j, double xi);   // V_{j+1}
double shapeVd(int j, double xi);  // dV/dxi

/// Gauss-Legendre nodes and weights on [0, 1].
void gaussLegendre01(int n, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace tethys
