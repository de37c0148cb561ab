#include "spectra.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>

namespace tethys::testing {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
}

Eigen::VectorXd symmetricEigenvalues(const Eigen::MatrixXd& a) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
}

LinearResponse::LinearResponse(const Eigen::MatrixXd& a, const Eigen::VectorXd& x0) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(a);
  lambda_ = eig.eigenvalues();
  vectors_ = eig.eigenvectors();
  coefficients_ = vectors_.colPivHouseholderQr().solve(x0.cast<std::complex<double>>());
}

Eigen::VectorXd LinearResponse::at(double t) const {
  Eigen::VectorXcd e(lambda_.size());
  for (Eigen::Index i = 0; i < lambda_.size(); ++i)
    e[i] = std::exp(lambda_[i] * t) * coefficients_[i];
  return (vectors_ * e).real();
}

}  // namespace tethys::testing
