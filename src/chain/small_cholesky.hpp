// Cholesky factorization of a small symmetric positive-definite matrix, and triangular solves
// with its factor. Eigen's solvers, even for fixed sizes, send a right-hand side of several
// columns through the blocking and packing of their level-3 kernels, which at n = 3..14 costs
// several times the arithmetic. Here, for a size N known at compile time, every loop has a
// constant trip count (the compiler unrolls them); the right-hand sides are stored row-major so
// that each update is one short vector operation over all of them; nothing is heap allocated.
// N = kRuntimeSize takes the size n at run time (the same arithmetic, loops not unrolled).
//
// The factor's layout, one for every user: L is n x n, row-major, L[i * n + j] for j < i, and its
// diagonal holds 1 / L_ii (the solves only divide by L_ii).
#pragma once

#include <cmath>

namespace tethys {

inline constexpr int kRuntimeSize = -1;

namespace cholesky {

/// Factors M (n x n, column-major; only its lower triangle is read) into L (layout above).
/// Returns false if M is not numerically positive definite (a NaN included).
template <int N>
inline bool factor(int n_runtime, const double* M, double* L) {
  const int n = N == kRuntimeSize ? n_runtime : N;
  for (int j = 0; j < n; ++j) {
    double d = M[j * n + j];
    for (int k = 0; k < j; ++k) d -= L[j * n + k] * L[j * n + k];
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / std::sqrt(d);
    L[j * n + j] = inv;
    for (int i = j + 1; i < n; ++i) {
      double s = M[j * n + i];  // M(i, j)
      for (int k = 0; k < j; ++k) s -= L[i * n + k] * L[j * n + k];
      L[i * n + j] = s * inv;
    }
  }
  return true;
}

// Runs `solve` on x (n rows of R entries, row i at x + i * stride), through a local copy for a
// size known at compile time: x could alias L as far as the compiler knows, which would keep
// every update scalar (a reload of the factor after each store).
template <int N, int R, class Solve>
inline void onRows(int n, double* x, int stride, Solve&& solve) {
  if constexpr (N == kRuntimeSize) {
    solve(x, stride);
  } else {
    double w[N][R];
    for (int i = 0; i < N; ++i)
      for (int r = 0; r < R; ++r) w[i][r] = x[i * stride + r];
    solve(&w[0][0], R);
    for (int i = 0; i < N; ++i)
      for (int r = 0; r < R; ++r) x[i * stride + r] = w[i][r];
  }
}

// The substitutions on rows w (n rows of R entries at stride ws), in place.
template <int N, int R>
inline void lowerRows(int n_runtime, const double* L, double* w, int ws) {  // L W = X
  const int n = N == kRuntimeSize ? n_runtime : N;
  for (int i = 0; i < n; ++i) {
    double* wi = w + i * ws;
    for (int k = 0; k < i; ++k) {
      const double lik = L[i * n + k];
      const double* wk = w + k * ws;
      for (int r = 0; r < R; ++r) wi[r] -= lik * wk[r];
    }
    const double d = L[i * n + i];
    for (int r = 0; r < R; ++r) wi[r] *= d;
  }
}

template <int N, int R>
inline void upperRows(int n_runtime, const double* L, double* w, int ws) {  // L^T W = X
  const int n = N == kRuntimeSize ? n_runtime : N;
  for (int i = n - 1; i >= 0; --i) {
    double* wi = w + i * ws;
    for (int k = i + 1; k < n; ++k) {
      const double lki = L[k * n + i];
      const double* wk = w + k * ws;
      for (int r = 0; r < R; ++r) wi[r] -= lki * wk[r];
    }
    const double d = L[i * n + i];
    for (int r = 0; r < R; ++r) wi[r] *= d;
  }
}

/// Solves L W = X in place for R right-hand sides (row i of X at x + i * stride).
template <int N, int R>
inline void solveLower(int n, const double* L, double* x, int stride) {
  onRows<N, R>(n, x, stride, [=](double* w, int ws) { lowerRows<N, R>(n, L, w, ws); });
}

/// Solves L^T W = X in place (same layout as solveLower).
template <int N, int R>
inline void solveUpper(int n, const double* L, double* x, int stride) {
  onRows<N, R>(n, x, stride, [=](double* w, int ws) { upperRows<N, R>(n, L, w, ws); });
}

/// Solves L L^T W = X in place (same layout as solveLower).
template <int N, int R>
inline void solve(int n, const double* L, double* x, int stride) {
  onRows<N, R>(n, x, stride, [=](double* w, int ws) {
    lowerRows<N, R>(n, L, w, ws);
    upperRows<N, R>(n, L, w, ws);
  });
}

}  // namespace cholesky

/// A factor of compile-time size N in its own storage (the joints' 3 x 3 blocks).
template <int N>
struct SmallCholesky {
  // Left uninitialised: factor writes it before any read (zeroing it on every construction was
  // a measurable part of the per-link cost).
  double L[N * N];

  /// Factors M (N x N, column-major; only the lower triangle is read). Returns false if M is not
  /// numerically positive definite.
  bool factor(const double* M) { return cholesky::factor<N>(N, M, L); }

  /// Solves M X = B in place, X = B being N x R and row-major (x[i * R + r]).
  template <int R>
  void solveInPlace(double* x) const {
    cholesky::solve<N, R>(N, L, x, R);
  }
};

}  // namespace tethys
