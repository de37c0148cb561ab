// SmallCholesky<N> and the cholesky:: kernels (the per-link and joint-block solvers of the hot
// path, with compile-time and run-time sizes) against Eigen's LLT on random symmetric
// positive-definite matrices, including badly conditioned ones like the links' mass matrices,
// and their refusal of matrices that are not positive definite.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "chain/small_cholesky.hpp"

namespace tethys {
namespace {

// A random SPD matrix of size n with eigenvalues spread over `decades` decades: Q diag(10^-k) Q^T.
Eigen::MatrixXd randomSpd(std::mt19937& rng, int n, double decades) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = u(rng);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = std::pow(10.0, -decades * i / std::max(n - 1, 1));
  return Q * d.asDiagonal() * Q.transpose();
}

template <int N>
Eigen::Matrix<double, N, N> randomSpd(std::mt19937& rng, double decades) {
  return randomSpd(rng, N, decades);
}

template <int N, int R>
void checkAgainstEigen(double decades, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix<double, N, N> M = randomSpd<N>(rng, decades);
    Eigen::Matrix<double, N, R, (R == 1 ? Eigen::ColMajor : Eigen::RowMajor)> X;
    for (int i = 0; i < N; ++i)
      for (int r = 0; r < R; ++r) X(i, r) = u(rng);
    // (Eigen's LLT at run-time size, one instantiation for every N and R)
    const Eigen::MatrixXd expected =
        Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(M)).solve(Eigen::MatrixXd(X));
    SmallCholesky<N> f;
    ASSERT_TRUE(f.factor(M.data()));
    f.template solveInPlace<R>(X.data());
    // Both are backward stable: their difference is bounded by about cond(M) eps.
    const double rel = (Eigen::MatrixXd(X) - expected).norm() / expected.norm();
    worst = std::max(worst, rel);
    EXPECT_LE(rel, 10.0 * std::pow(10.0, decades) * 2.2e-16) << "N " << N << " R " << R;
  }
  std::printf("N = %d, R = %d, cond 1e%.0f: largest relative difference from Eigen %.2e\n", N, R,
              decades, worst);
}

TEST(SmallCholesky, MatchesEigenWellConditioned) {
  checkAgainstEigen<3, 1>(1.0, 1);
  checkAgainstEigen<3, 3>(1.0, 2);
  checkAgainstEigen<5, 8>(2.0, 3);
  checkAgainstEigen<8, 8>(2.0, 4);
  checkAgainstEigen<11, 8>(2.0, 5);
}

// The links' Schur complements reach condition numbers near 1e8 (chain_solve_test).
TEST(SmallCholesky, MatchesEigenIllConditioned) {
  checkAgainstEigen<5, 8>(8.0, 6);
  checkAgainstEigen<11, 8>(8.0, 7);
}

TEST(SmallCholesky, RefusesIndefiniteAndSingular) {
  std::mt19937 rng(8);
  Eigen::Matrix<double, 5, 5> M = randomSpd<5>(rng, 1.0);
  SmallCholesky<5> f;
  EXPECT_TRUE(f.factor(M.data()));
  Eigen::Matrix<double, 5, 5> indefinite = M;
  indefinite(4, 4) = -1.0;  // a negative diagonal entry: not positive definite
  EXPECT_FALSE(f.factor(indefinite.data()));
  const Eigen::Matrix<double, 5, 5> singular = Eigen::Matrix<double, 5, 5>::Zero();
  EXPECT_FALSE(f.factor(singular.data()));
  Eigen::Matrix<double, 5, 5> nan = M;
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(f.factor(nan.data()));
}

// The kernels one by one, for a size known at compile time (N) and at run time, on a block of R
// columns inside wider rows (stride 8, as the link solve's right-hand sides): L W = X against
// Eigen's triangular solve with its factor, then L^T, then both.
template <int N, int R>
void checkKernels(int n, double decades, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int size = N == kRuntimeSize ? n : N;
  const Eigen::MatrixXd M = randomSpd(rng, size, decades);
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  std::vector<double> L(size * size);
  ASSERT_TRUE(cholesky::factor<N>(size, M.data(), L.data()));
  constexpr int kStride = 8;
  Eigen::Matrix<double, Eigen::Dynamic, kStride, Eigen::RowMajor> X(size, kStride);
  for (int i = 0; i < size; ++i)
    for (int r = 0; r < kStride; ++r) X(i, r) = u(rng);
  const Eigen::MatrixXd B = X.middleCols(1, R);
  const Eigen::MatrixXd lower = llt.matrixL().solve(B);
  const Eigen::MatrixXd upper = llt.matrixU().solve(B);
  const Eigen::MatrixXd both = llt.solve(B);
  const double bound = 10.0 * std::pow(10.0, decades) * 2.2e-16;
  for (int kernel = 0; kernel < 3; ++kernel) {
    Eigen::Matrix<double, Eigen::Dynamic, kStride, Eigen::RowMajor> W = X;
    double* x = W.data() + 1;  // columns 1 .. R of the 8-wide rows
    const Eigen::MatrixXd* expected = kernel == 0 ? &lower : kernel == 1 ? &upper : &both;
    if (kernel == 0) cholesky::solveLower<N, R>(size, L.data(), x, kStride);
    if (kernel == 1) cholesky::solveUpper<N, R>(size, L.data(), x, kStride);
    if (kernel == 2) cholesky::solve<N, R>(size, L.data(), x, kStride);
    const Eigen::MatrixXd got = W.middleCols(1, R);
    EXPECT_LE((got - *expected).norm(), bound * expected->norm())
        << "N " << N << " n " << size << " R " << R << " kernel " << kernel;
    // The columns outside the block are left alone.
    EXPECT_EQ(W.col(0), X.col(0));
    if (R + 1 < kStride) EXPECT_EQ(W.rightCols(kStride - 1 - R), X.rightCols(kStride - 1 - R));
  }
}

TEST(CholeskyKernels, MatchEigenAtCompileTimeAndRunTimeSizes) {
  checkKernels<5, 7>(5, 2.0, 9);
  checkKernels<5, 1>(5, 8.0, 10);
  checkKernels<3, 1>(3, 1.0, 11);
  checkKernels<kRuntimeSize, 7>(17, 2.0, 12);  // a tether with 5 modes per direction
  checkKernels<kRuntimeSize, 1>(14, 8.0, 13);
  checkKernels<kRuntimeSize, 7>(1, 0.0, 14);
}

TEST(CholeskyKernels, RuntimeSizeRefusesIndefinite) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(6, 6);
  std::vector<double> L(36);
  EXPECT_TRUE(cholesky::factor<kRuntimeSize>(6, M.data(), L.data()));
  M(5, 5) = 0.0;
  EXPECT_FALSE(cholesky::factor<kRuntimeSize>(6, M.data(), L.data()));
  M(5, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cholesky::factor<kRuntimeSize>(6, M.data(), L.data()));
}

}  // namespace
}  // namespace tethys
