// Cholesky factorization of a small symmetric positive-definite matrix whose size is known at
// compile time, and solves with it. Eigen's solvers, even for fixed sizes, send a right-hand side
// of several columns through the blocking and packing of their level-3 kernels, which at
// n = 3..14 costs several times the arithmetic. Here every loop has a constant trip count (the
// compiler unrolls them), the right-hand sides are stored row-major so that each update is one
// short vector operation over all of them, and nothing is heap allocated.
#pragma once

#include <cmath>

namespace tethys {

template <int N>
struct SmallCholesky {
  // Left uninitialised: factor writes them before any read (zeroing them on every construction
  // was a measurable part of the per-link cost).
  double L[N][N];      // lower factor, L[i][j] for j <= i
  double inv_diag[N];  // 1 / L[i][i]

  /// Factors M (N x N, column-major; only the lower triangle is read). Returns false if M is not
  /// numerically positive definite.
  bool factor(const double* M) {
    for (int j = 0; j < N; ++j) {
      double d = M[j * N + j];
      for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
      if (!(d > 0.0)) return false;
      L[j][j] = std::sqrt(d);
      inv_diag[j] = 1.0 / L[j][j];
      for (int i = j + 1; i < N; ++i) {
        double s = M[j * N + i];  // M(i, j)
        for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
        L[i][j] = s * inv_diag[j];
      }
    }
    return true;
  }

  /// Solves M X = B in place, X = B being N x R and row-major (x[i * R + r]). The work is done
  /// on a local copy: x could alias the factor as far as the compiler knows, which would keep
  /// every update scalar (a reload of the factor after each store).
  template <int R>
  void solveInPlace(double* x) const {
    double w[N][R];
    for (int i = 0; i < N; ++i)
      for (int r = 0; r < R; ++r) w[i][r] = x[i * R + r];
    for (int i = 0; i < N; ++i) {  // L W = B
      for (int k = 0; k < i; ++k) {
        const double lik = L[i][k];
        for (int r = 0; r < R; ++r) w[i][r] -= lik * w[k][r];
      }
      const double d = inv_diag[i];
      for (int r = 0; r < R; ++r) w[i][r] *= d;
    }
    for (int i = N - 1; i >= 0; --i) {  // L^T X = W
      for (int k = i + 1; k < N; ++k) {
        const double lki = L[k][i];
        for (int r = 0; r < R; ++r) w[i][r] -= lki * w[k][r];
      }
      const double d = inv_diag[i];
      for (int r = 0; r < R; ++r) w[i][r] *= d;
    }
    for (int i = 0; i < N; ++i)
      for (int r = 0; r < R; ++r) x[i * R + r] = w[i][r];
  }
};

}  // namespace tethys
