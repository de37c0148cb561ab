// The one gravity routine (src/mechanics/gravity.cpp, docs/theory.md 3.1) against independent
// forms: T 9 against the exact potential of point masses, its force and torque against finite
// differences of its own potential, and the field's Hessian against differences of its gradient.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "../support/random_chain.hpp"
#include "mechanics/gravity.hpp"

namespace tethys {
namespace {

constexpr double kMu = 3.986004418e14;  // [m^3/s^2] Earth

struct Cloud {  // point masses x_i (body axes) of mass m_i: S and Pi of T 9 are their sums
  std::vector<Vec3> x;
  std::vector<double> m;
  double mass() const { return std::accumulate(m.begin(), m.end(), 0.0); }
  Vec3 S() const {
    Vec3 s = Vec3::Zero();
    for (size_t i = 0; i < x.size(); ++i) s += m[i] * x[i];
    return s;
  }
  Mat3 Pi() const {
    Mat3 p = Mat3::Zero();
    for (size_t i = 0; i < x.size(); ++i) p += m[i] * x[i] * x[i].transpose();
    return p;
  }
};

Cloud randomCloud(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Cloud c;
  for (int i = 0; i < 5; ++i) {
    c.x.push_back(size * testing::drawVec3([&] { return u(rng); }));
    c.m.push_back(100.0 * (1.5 + u(rng)));
  }
  return c;
}

// A rotation drawn from rng (Eigen's UnitRandom would draw from the C library's rand()).
Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return testing::drawQuat([&] { return n(rng); }).toRotationMatrix();
}

TEST(Gravity, SecondOrderExpansionOfThePointMassPotential) {
  // T 9 is -mu sum m_i / |D + T x_i| to second order in |x|/D: the remainder is third order,
  // (|x|/D)^3 of the point-mass term. Halving the body's size must cut the error by 8.
  std::mt19937 rng(7);
  const Vec3 D(6.7e6, -1.2e6, 0.4e6);
  const Mat3 T = Quat(0.3, -0.5, 0.7, 0.2).normalized().toRotationMatrix();
  const Cloud unit = randomCloud(rng, 1.0);
  double previous = 0.0;
  for (double size : {40e3, 20e3, 10e3}) {
    Cloud c = unit;
    for (Vec3& x : c.x) x *= size;
    long double exact = 0.0L;  // the point-mass sum, in extended precision
    for (size_t i = 0; i < c.x.size(); ++i) {
      const Vec3 r = D + T * c.x[i];
      exact -= static_cast<long double>(kMu * c.m[i]) / static_cast<long double>(r.norm());
    }
    const double V = detail::bodyGravity(kMu, c.mass(), c.S(), c.Pi(), T, D).potential;
    const double error = std::abs(static_cast<double>(V - exact));
    const double bound = kMu * c.mass() / D.norm() * std::pow(size * std::sqrt(3.0) / D.norm(), 3);
    EXPECT_LT(error, bound) << size;
    if (previous > 0.0) EXPECT_NEAR(previous / error, 8.0, 0.8) << size;
    previous = error;
  }
}

TEST(Gravity, ForceAndTorqueAreGradientsOfThePotential) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Cloud c = randomCloud(rng, 500.0);
    const Mat3 T = randomRotation(rng);
    const Vec3 D = randomRotation(rng) * Vec3(6.8e6, 0.0, 0.0);
    const detail::BodyGravity g = detail::bodyGravity(kMu, c.mass(), c.S(), c.Pi(), T, D);
    auto V = [&](const Mat3& Tp, const Vec3& Dp) {
      return detail::bodyGravity(kMu, c.mass(), c.S(), c.Pi(), Tp, Dp).potential;
    };
    // Force: -dV/dD by central differences (h = 1 m: truncation (h/D)^2 ~ 2e-14 relative).
    Vec3 F_fd;
    for (int i = 0; i < 3; ++i) {
      const Vec3 h = Vec3::Unit(i);
      F_fd[i] = -(V(T, D + h) - V(T, D - h)) / 2.0;
    }
    // The potential is ~3e10 J; its difference in 2 m is ~1e4 J: rounding 3e10 * 1e-16 / 2.
    EXPECT_LT((F_fd - g.force).norm(), 1e-5 * g.force.norm() + 1e-5) << trial;
    // Torque about the origin, body axes: -dV/dtheta for T(theta) = T exp([theta]x).
    Vec3 tau_fd;
    const double a = 1e-4;  // [rad]
    for (int i = 0; i < 3; ++i) {
      const Mat3 Rp = Eigen::AngleAxisd(a, Vec3::Unit(i)).toRotationMatrix();
      const Mat3 Rm = Eigen::AngleAxisd(-a, Vec3::Unit(i)).toRotationMatrix();
      tau_fd[i] = -(V(T * Rp, D) - V(T * Rm, D)) / (2.0 * a);
    }
    // The moment part of V (~1e2 J) carries the torque; rounding of the whole V (3e10 J) over
    // the 2e-4 rad difference is 1.5e-2 N m: compare with that floor.
    EXPECT_LT((tau_fd - g.torque_B).norm(), 1e-4 * g.torque_B.norm() + 3e-2) << trial;
  }
}

TEST(Gravity, FieldHessianIsTheGradientsDerivative) {
  const Vec3 r(5.1e6, 4.0e6, -1.3e6);
  const detail::GravityField f = detail::pointMassField(kMu, r);
  EXPECT_NEAR(f.potential, -kMu / r.norm(), 1e-15 * kMu / r.norm());
  EXPECT_LT((f.gradient - kMu * r / std::pow(r.norm(), 3)).norm(), 1e-15 * f.gradient.norm());
  for (int i = 0; i < 3; ++i) {
    const Vec3 h = 10.0 * Vec3::Unit(i);  // [m]
    const Vec3 col = (detail::pointMassField(kMu, r + h).gradient -
                      detail::pointMassField(kMu, r - h).gradient) /
                     20.0;
    EXPECT_LT((col - f.hessian.col(i)).norm(), 1e-8 * f.hessian.norm()) << i;
  }
  EXPECT_NEAR(f.hessian.trace(), 0.0, 1e-15 * f.hessian.norm());  // Laplace: harmonic field
}

}  // namespace
}  // namespace tethys
