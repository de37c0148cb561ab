#include "mechanics/gravity.hpp"

#include <cmath>

namespace tethys::detail {

GravityField pointMassField(double mu, const Vec3& r) {
  const double d2 = r.squaredNorm(), d = std::sqrt(d2), id3 = 1.0 / (d2 * d);
  const Vec3 rhat = r / d;
  GravityField f;
  f.potential = -mu / d;
  f.gradient = mu * id3 * r;
  f.hessian = mu * id3 * (Mat3::Identity() - 3.0 * rhat * rhat.transpose());
  return f;
}

ZonalField zonalField(const EnvironmentModel& env, const Vec3& r) {
  return zonalField(env, env.pole_P, r, 1.0 / r.norm());
}

namespace {

// The Legendre recurrences' coefficients (2n + 1)/(n + 1) and n/(n + 1), n = 0..3 (no division
// in the hot path).
constexpr double kLegendreA[] = {1.0, 3.0 / 2.0, 5.0 / 3.0, 7.0 / 4.0};
constexpr double kLegendreB[] = {0.0, 1.0 / 2.0, 2.0 / 3.0, 3.0 / 4.0};

// J_2 .. J_N (N = 2, 3, 4: the loops unroll).
template <int N>
ZonalField zonalTerms(double mu, double radius, const Vec3& pole, const Vec3& r, double inv_r) {
  ZonalField f;
  const Vec3 rhat = r * inv_r;
  const double s = rhat.dot(pole);  // sine of the geocentric latitude
  // Legendre P_n(s) and P_n'(s) by their recurrences (no division by cos(lat): the poles are
  // regular): (n + 1) P_n+1 = (2n + 1) s P_n - n P_n-1 and P_n+1' = P_n-1' + (2n + 1) P_n.
  double P[N + 1] = {1.0, s}, dP[N + 1] = {0.0, 1.0};
  for (int n = 1; n < N; ++n) {
    P[n + 1] = kLegendreA[n] * s * P[n] - kLegendreB[n] * P[n - 1];
    dP[n + 1] = dP[n - 1] + (2 * n + 1) * P[n];
  }
  // grad [r^-(n+1) P_n(s)] = r^-(n+2) [-((n + 1) P_n + s P_n') rhat + P_n' k] (T 33).
  double radial = 0.0, polar = 0.0;
  const double R_over_r = radius * inv_r;
  double ratio = mu * inv_r * R_over_r;  // mu/r (R/r)^n, built up from n = 1
  for (int n = 2; n <= N; ++n) {
    ratio *= R_over_r;
    const double c = kEgm96J[n] * ratio;  // mu J_n R^n / r^(n+1)
    f.potential += c * P[n];
    radial += c * ((n + 1) * P[n] + s * dP[n]);
    polar += c * dP[n];
  }
  f.acceleration = inv_r * (radial * rhat - polar * pole);
  return f;
}

}  // namespace

ZonalField zonalField(const EnvironmentModel& env, const Vec3& pole, const Vec3& r, double inv_r) {
  switch (env.zonal_degree) {
    case 2:
      return zonalTerms<2>(env.mu, env.zonal_radius, pole, r, inv_r);
    case 3:
      return zonalTerms<3>(env.mu, env.zonal_radius, pole, r, inv_r);
    case 4:
      return zonalTerms<4>(env.mu, env.zonal_radius, pole, r, inv_r);
    default:
      return {};  // no zonal terms (validation admits degrees 2 to 4)
  }
}

// T 9: V = -mu m/D + mu D.S/D^3 + mu/(2 D^3) [tr Pi - 3 D^T Pi D / D^2], the expansion of
// -mu int dm/|D + x| to second order in |x|/D, with S = int x dm and Pi = int x x^T dm.
BodyGravity bodyGravity(double mu, double m, const Vec3& S_B, const Mat3& Pi_B, const Mat3& T,
                        const Vec3& D) {
  // Every term in body axes (d = T^T D: V is invariant, and grad_D V = T grad_d V), so that
  // neither S nor Pi is turned into P.
  const Vec3 d_B = T.transpose() * D;
  const double d2 = D.squaredNorm(), d = std::sqrt(d2);
  const double id3 = 1.0 / (d2 * d), id5 = id3 / d2, id7 = id5 / d2;
  const double DS = d_B.dot(S_B), trPi = Pi_B.trace();
  const Vec3 PiD_B = Pi_B * d_B;
  const double DPiD = d_B.dot(PiD_B);
  BodyGravity g;
  g.potential = -mu * m / d + mu * DS * id3 + 0.5 * mu * trPi * id3 - 1.5 * mu * DPiD * id5;
  const Vec3 grad_B =
      (mu * m * id3 - 3.0 * mu * DS * id5 - 1.5 * mu * trPi * id5 + 7.5 * mu * DPiD * id7) * d_B +
      mu * id3 * S_B - 3.0 * mu * id5 * PiD_B;
  g.force = -(T * grad_B);
  // The torque's terms are all small: body axes.
  g.torque_B = -mu * id3 * S_B.cross(d_B) + 3.0 * mu * id5 * PiD_B.cross(d_B);
  return g;
}

double gravityMomentPotential(double mu, const Vec3& S, const Mat3& Pi, const Vec3& r) {
  const double d2 = r.squaredNorm(), d = std::sqrt(d2), id3 = 1.0 / (d2 * d), id5 = id3 / d2;
  return mu * r.dot(S) * id3 + 0.5 * mu * Pi.trace() * id3 - 1.5 * mu * r.dot(Pi * r) * id5;
}

}  // namespace tethys::detail
