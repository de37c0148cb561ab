// The leaves the dynamics stand on: every kind of prescribed profile (values, derivatives against
// finite differences, breakpoints, one-sided limits, rate jumps, extremes, refused arguments) and
// the Kepler orbit (its integrals, periodicity, and the classical elements against a published
// state vector).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tethys/errors.hpp"
#include "tethys/orbit.hpp"
#include "tethys/profile.hpp"

namespace tethys {
namespace {

// Rate and acceleration of p at t (away from breakpoints) against central differences.
void expectConsistentDerivatives(const Profile& p, double t, double scale) {
  const double h = 1e-4;
  const ProfileSample s = p(t), sp = p(t + h), sm = p(t - h);
  EXPECT_NEAR(s.rate, (sp.value - sm.value) / (2 * h), 1e-6 * scale) << t;
  EXPECT_NEAR(s.accel, (sp.rate - sm.rate) / (2 * h), 1e-6 * scale) << t;
}

TEST(Profile, Constant) {
  const Profile p = Profile::constant(3.5);
  EXPECT_EQ(p(12.0).value, 3.5);
  EXPECT_EQ(p(12.0).rate, 0.0);
  EXPECT_TRUE(p.breakpoints().empty());
  EXPECT_EQ(p.minValue(), 3.5);
  EXPECT_EQ(p.rateJump(0.0), 0.0);
}

// 100 -> 300 over [10, 110]: rate 2, held outside; one-sided at both ends; rate jumps +2, -2.
TEST(Profile, LinearIsHeldOutsideAndJumpsAtItsEnds) {
  const Profile p = Profile::linear(100.0, 300.0, 100.0, 10.0);
  EXPECT_EQ(p(0.0).value, 100.0);
  EXPECT_DOUBLE_EQ(p(60.0).value, 200.0);
  EXPECT_DOUBLE_EQ(p(60.0).rate, 2.0);
  EXPECT_EQ(p(200.0).value, 300.0);
  EXPECT_EQ(p(10.0, ProfileSide::kBefore).rate, 0.0);  // from before the start: held
  EXPECT_DOUBLE_EQ(p(10.0, ProfileSide::kAfter).rate, 2.0);
  EXPECT_DOUBLE_EQ(p(110.0, ProfileSide::kBefore).rate, 2.0);  // from before the end: still reeling
  EXPECT_EQ(p(110.0, ProfileSide::kAfter).rate, 0.0);
  EXPECT_DOUBLE_EQ(p.rateJump(10.0), 2.0);
  EXPECT_DOUBLE_EQ(p.rateJump(110.0), -2.0);
  EXPECT_EQ(p.rateJump(50.0), 0.0);
  EXPECT_EQ(p.breakpoints(), (std::vector<double>{10.0, 110.0}));
  EXPECT_EQ(p.minValue(), 100.0);
  EXPECT_EQ(p.maxValue(), 300.0);
}

TEST(Profile, ExponentialSmoothSinusoidalDerivatives) {
  const Profile e = Profile::exponential(200.0, 20000.0, 1000.0);
  EXPECT_NEAR(e(500.0).value, 2000.0, 1e-9);  // geometric mean at mid-time
  const Profile s = Profile::smooth(100.0, 300.0, 100.0);
  EXPECT_NEAR(s(50.0).value, 200.0, 1e-12);  // s(1/2) = 1/2
  for (double t : {0.0, 100.0}) {            // zero rate and acceleration at both ends
    EXPECT_NEAR(s(t, ProfileSide::kAfter).rate, 0.0, 1e-12);
    EXPECT_NEAR(s(t, ProfileSide::kBefore).accel, 0.0, 1e-12);
  }
  const Profile w = Profile::sinusoidal(1.0, 0.5, 0.01, 0.3);
  EXPECT_DOUBLE_EQ(w.minValue(), 0.5);
  EXPECT_DOUBLE_EQ(w.maxValue(), 1.5);
  EXPECT_DOUBLE_EQ(w.frequency(), 0.01);
  for (double t : {17.0, 333.0, 777.0}) {
    expectConsistentDerivatives(e, t, 2e4);
    expectConsistentDerivatives(w, t, 1.0);
  }
  for (double t : {17.0, 61.0, 93.0}) expectConsistentDerivatives(s, t, 300.0);
  EXPECT_EQ(e.rateJump(0.0),
            e(0.0, ProfileSide::kAfter).rate);  // an exponential reel starts impulsively
}

// A clamped cubic spline: through its knots, zero slope at the ends, continuous second
// derivative at interior knots, derivatives consistent inside; held outside.
TEST(Profile, TableIsAClampedC2Spline) {
  const std::vector<double> t = {0.0, 40.0, 100.0, 130.0, 200.0};
  const std::vector<double> y = {200.0, 260.0, 250.0, 400.0, 410.0};
  const Profile p = Profile::table(t, y);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(p(t[i], ProfileSide::kBefore).value, y[i], 1e-9);
    EXPECT_NEAR(p(t[i], ProfileSide::kAfter).value, y[i], 1e-9);
  }
  EXPECT_NEAR(p(0.0, ProfileSide::kAfter).rate, 0.0, 1e-12);
  EXPECT_NEAR(p(200.0, ProfileSide::kBefore).rate, 0.0, 1e-12);
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_NEAR(p(t[i] - 1e-9).accel, p(t[i] + 1e-9).accel, 1e-6) << t[i];
    EXPECT_NEAR(p(t[i] - 1e-9).rate, p(t[i] + 1e-9).rate, 1e-6) << t[i];
  }
  for (double tt : {13.0, 77.0, 115.0, 180.0}) expectConsistentDerivatives(p, tt, 400.0);
  EXPECT_EQ(p(-5.0).value, 200.0);
  EXPECT_EQ(p(250.0).value, 410.0);
  EXPECT_EQ(p.breakpoints(), (std::vector<double>{0.0, 200.0}));
  EXPECT_GE(p.maxValue(), 410.0);  // sampled densely: the spline may overshoot its knots
}

TEST(Profile, RefusesArgumentsItCannotRepresent) {
  EXPECT_THROW(Profile::table({0.0, 10.0, 5.0}, {1.0, 2.0, 3.0}), SpecError);
  EXPECT_THROW(Profile::table({0.0}, {1.0}), SpecError);
  EXPECT_THROW(Profile::table({0.0, 1.0}, {1.0}), SpecError);
  EXPECT_THROW(Profile::linear(1.0, 2.0, 0.0), SpecError);
  EXPECT_THROW(Profile::exponential(0.0, 2.0, 10.0), SpecError);
  EXPECT_THROW(Profile::sinusoidal(0.0, 1.0, -1.0, 0.0), SpecError);
}

// The orbit's integrals: energy -mu / (2 a), angular momentum sqrt(mu a (1 - e^2)), period
// 2 pi sqrt(a^3 / mu), and the state after one period, for a circular, an eccentric and a
// highly eccentric orbit (Newton on Kepler's equation must converge there too).
TEST(KeplerOrbit, IntegralsAndPeriodicity) {
  const double mu = kEarthMu;
  for (double e : {0.0, 0.1, 0.9}) {
    const double a = kEarthRadius + 7000e3;
    const KeplerOrbit orbit(mu, a, e, 0.4);
    EXPECT_NEAR(orbit.period(), 2 * kPi * std::sqrt(a * a * a / mu), 1e-9);
    const OrbitState s0 = orbit.at(0.0);
    EXPECT_NEAR(s0.r.normalized().x(), 1.0, 1e-15);  // P's x axis is the initial position
    for (double t : {0.0, 1234.5, 0.37 * orbit.period(), 3.9 * orbit.period()}) {
      const OrbitState s = orbit.at(t);
      const double r = s.r.norm();
      EXPECT_NEAR(0.5 * s.v.squaredNorm() - mu / r, -mu / (2 * a), 1e-12 * mu / a) << e << t;
      EXPECT_NEAR(s.r.cross(s.v).norm(), std::sqrt(mu * a * (1 - e * e)),
                  1e-12 * std::sqrt(mu * a));
      EXPECT_NEAR(s.r.z(), 0.0, 1e-9);  // in P's x-y plane
      EXPECT_LT((s.a + mu / (r * r * r) * s.r).norm(), 1e-15 * mu / (r * r));
    }
    const OrbitState s1 = orbit.at(orbit.period());
    EXPECT_LT((s1.r - s0.r).norm(), 1e-6 * a) << e;
    EXPECT_LT((s1.v - s0.v).norm(), 1e-6 * s0.v.norm()) << e;
  }
}

// Classical elements to the Earth-centred inertial frame against H. D. Curtis, "Orbital
// Mechanics for Engineering Students", Example 4.3: the state r = (-6045, -3490, 2500) km,
// v = (-3.457, 6.618, 2.533) km/s with mu = 398600 km^3/s^2, whose elements the book prints as
// a = 8788 km, e = 0.1712, i = 153.2 deg, RAAN = 255.3 deg, argument of perigee 20.07 deg, true
// anomaly 28.45 deg. Four digits move the state by 6 km (i alone by 0.05 deg), so the elements
// below are the same to nine digits, from the standard state-to-elements algorithm (Curtis,
// Algorithm 4.2) applied to the book's state; they must give it back to rounding.
TEST(KeplerOrbit, ElementsToStateMatchAPublishedExample) {
  Vec3 r, v;
  keplerToCartesian(398600e9, 8788.09511738e3, 0.171212346284, 153.249228518 * kDegToRad,
                    255.279285334 * kDegToRad, 20.0683166506 * kDegToRad, 28.4456283066 * kDegToRad,
                    r, v);
  EXPECT_LT((r - Vec3(-6045e3, -3490e3, 2500e3)).norm(), 1.0);  // [m]
  EXPECT_LT((v - Vec3(-3457.0, 6618.0, 2533.0)).norm(), 1e-3);  // [m/s]
}

TEST(Rotations, AnglesRoundTrip) {
  for (const Vec3 a : {Vec3(0.3, -0.4, 1.2), Vec3(-2.9, 1.4, -0.1), Vec3(1.0, 0.0, 3.0)}) {
    const Mat3 T = rotation321(a.x(), a.y(), a.z());
    EXPECT_LT((T * T.transpose() - Mat3::Identity()).norm(), 1e-15);
    EXPECT_LT((angles321(T) - a).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace tethys
