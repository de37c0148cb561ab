#include "tethys/dynamics.hpp"

namespace tethys {

// Eq. (17): V = -mu m/D + mu D.S/D^3 + mu/(2 D^3) [tr Pi - 3 D^T Pi D / D^2], the expansion of
// -mu int dm/|D + r| to second order in |r|/D, with S = int r dm and Pi = int r r^T dm.
// The force is the exact gradient of this truncated potential, so energy is conserved.
double gravityPotential(double mu, double m, const Vec3& S, const Mat3& Pi, const Vec3& D,
                        Vec3* force) {
  const double d2 = D.squaredNorm(), d = std::sqrt(d2);
  const double id3 = 1.0 / (d2 * d), id5 = id3 / d2, id7 = id5 / d2;
  const double DS = D.dot(S), trPi = Pi.trace();
  const Vec3 PiD = Pi * D;
  const double DPiD = D.dot(PiD);
  if (force) {
    const Vec3 grad = mu * m * id3 * D + mu * id3 * S - 3.0 * mu * DS * id5 * D -
                      1.5 * mu * trPi * id5 * D - 3.0 * mu * id5 * PiD + 7.5 * mu * DPiD * id7 * D;
    *force = -grad;
  }
  return -mu * m / d + mu * DS * id3 + 0.5 * mu * trPi * id3 - 1.5 * mu * DPiD * id5;
}

double gravityMomentPotential(double mu, const Vec3& S, const Mat3& Pi, const Vec3& D) {
  const double d2 = D.squaredNorm(), d = std::sqrt(d2), id3 = 1.0 / (d2 * d), id5 = id3 / d2;
  return mu * D.dot(S) * id3 + 0.5 * mu * Pi.trace() * id3 - 1.5 * mu * D.dot(Pi * D) * id5;
}

}  // namespace tethys
