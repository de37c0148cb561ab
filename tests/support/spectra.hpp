// Dense spectra for the tests' references: the eigenvalues of a real matrix, of a symmetric one,
// and the solution of x' = A x by the eigenvectors. Eigen's eigensolvers are compiled here once
// for every test (each instantiation costs a test's translation unit 10-25 s to compile).
#pragma once

#include <Eigen/Core>

namespace tethys::testing {

// The eigenvalues of a real square matrix (Eigen::EigenSolver, unordered).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a);

// The eigenvalues of a symmetric matrix, ascending (Eigen::SelfAdjointEigenSolver; the lower
// triangle is read).
Eigen::VectorXd symmetricEigenvalues(const Eigen::MatrixXd& a);

// x(t) = V exp(Lambda t) V^-1 x0 for x' = A x with a diagonalizable A (t in A's time unit).
class LinearResponse {
 public:
  LinearResponse(const Eigen::MatrixXd& a, const Eigen::VectorXd& x0);
  Eigen::VectorXd at(double t) const;
  const Eigen::VectorXcd& roots() const { return lambda_; }

 private:
  Eigen::VectorXcd lambda_;
  Eigen::MatrixXcd vectors_;
  Eigen::VectorXcd coefficients_;  // V^-1 x0
};

}  // namespace tethys::testing
