// Mean elements (docs/theory.md 11.8, T 84): the map and its inverse agree to rounding, and a
// lone body's mean orbit under J_2 alone (its output columns) holds still where its osculating
// orbit swings, its node and perigee turning at Brouwer's secular rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"
#include "tethys/environment.hpp"

namespace tethys {
namespace {

// The elements in a set that is regular at e = 0 and i = 0 (e sin M and e cos M would need M:
// the argument of latitude u = omega + f and e cos omega, e sin omega say the same).
std::array<double, 6> regular(const OrbitalElements& el) {
  const double s = std::sin(0.5 * el.inclination);
  return {el.semi_major_axis,
          el.eccentricity * std::cos(el.arg_perigee + el.raan),
          el.eccentricity * std::sin(el.arg_perigee + el.raan),
          s * std::cos(el.raan),
          s * std::sin(el.raan),
          el.arg_perigee + el.true_anomaly + el.raan};
}

// The map of a mean orbit to its osculating one and back: the same orbit to 1e-14 (the
// iteration's own convergence; the map is first order in J_2, its inverse exact).
TEST(MeanElements, TheInverseUndoesTheMap) {
  for (const double e : {0.0, 1e-4, 0.02, 0.3})
    for (const double inc_deg : {0.0, 28.5, 63.43, 97.0, 150.0}) {
      OrbitalElements mean;
      mean.semi_major_axis = kEarthRadius + 700e3;
      mean.eccentricity = e;
      mean.inclination = inc_deg * kDegToRad;
      mean.raan = 0.7;
      mean.arg_perigee = 2.1;
      mean.true_anomaly = -1.3;
      const OrbitalElements osc = osculatingFromMean(mean, kEgm96J[2], kEgm96Radius);
      const OrbitalElements back = meanFromOsculating(osc, kEgm96J[2], kEgm96Radius);
      const auto x = regular(mean), y = regular(back), z = regular(osc);
      EXPECT_NEAR(y[0] / x[0], 1.0, 1e-14) << e << " " << inc_deg;
      for (int k = 1; k < 5; ++k) EXPECT_NEAR(y[k], x[k], 1e-14) << e << " " << inc_deg << " " << k;
      EXPECT_NEAR(std::remainder(y[5] - x[5], 2 * kPi), 0.0, 1e-13) << e << " " << inc_deg;
      // (and the map moves the orbit by the order of J_2)
      double moved = std::abs(z[0] / x[0] - 1.0);
      for (int k = 1; k < 6; ++k) moved = std::max(moved, std::abs(z[k] - x[k]));
      EXPECT_GT(moved, 1e-4) << e << " " << inc_deg;
      // Without J_2 the mean orbit is the osculating one.
      const OrbitalElements same = meanFromOsculating(osc, 0.0, kEgm96Radius);
      const auto w = regular(same);
      EXPECT_NEAR(w[0] / z[0], 1.0, 1e-15);
      for (int k = 1; k < 5; ++k) EXPECT_NEAR(w[k], z[k], 1e-15);
    }
}

// A lone body on a 700 km orbit under J_2 alone for five orbits, its output table's columns
// every 20 s.
testing::Series fiveOrbitsUnderJ2(double e, double inc_deg) {
  const Model model = compile(testing::loneBodyUnderJ2(e, inc_deg * kDegToRad));
  SimulationSpec sim;
  sim.duration = 5.0 * model.orbit.period();
  sim.output_interval = 20.0;
  sim.rtol = sim.atol = 1e-12;
  testing::Series run = testing::runSeries(model, initialState(model), sim);
  EXPECT_TRUE(run.result.ok) << run.result.error;
  return run;
}

double spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi - *lo;
}

// An angle column [deg] unwrapped, in rad.
std::vector<double> unwrapped(const std::vector<double>& deg) {
  std::vector<double> v;
  for (const double d : deg) {
    const double x = d * kDegToRad;
    v.push_back(v.empty() ? x : v.back() + std::remainder(x - v.back(), 2 * kPi));
  }
  return v;
}

std::vector<double> radians(const std::vector<double>& deg) {
  std::vector<double> v;
  for (const double d : deg) v.push_back(d * kDegToRad);
  return v;
}

// Over five orbits of J_2 alone the osculating semi-major axis swings by twice 3/2 J_2 R^2/a
// sin^2 i (the first-order term of a circular orbit: 9.2 km at 700 km and 97 deg); the mean one
// holds to the theory's second order, J_2 times that with a coefficient of order one (measured:
// 1.3e-3 of the swing at 28.5 deg, 1.7e-3 at 97; the residual is at 2u and 4u, u the argument
// of latitude, and 4u has no first-order term). The mean node and (on the eccentric orbit) the
// mean perigee turn at the first-order secular rates of the mean orbit, dOmega/dt = -3/2 n J_2
// (R/p)^2 cos i and domega/dt = 3/4 n J_2 (R/p)^2 (4 - 5 sin^2 i), to their second order
// (terms of 3 J_2 (R/p)^2 = 2.6e-3 of the rate; measured 2.4e-3 at most).
TEST(MeanElements, HoldStillUnderJ2WhereTheOsculatingOnesSwing) {
  for (const double e : {0.001, 0.02})
    for (const double inc_deg : {28.5, 97.0}) {
      const testing::Series run = fiveOrbitsUnderJ2(e, inc_deg);
      const std::vector<double>& t = run["time_s"];
      const std::vector<double>& a_osc = run["osc_semi_major_axis_m"];
      const std::vector<double>& a_mean = run["mean_semi_major_axis_m"];
      const std::vector<double>& e_mean = run["mean_eccentricity"];
      const std::vector<double> i_osc = radians(run["osc_inclination_deg"]);
      const std::vector<double> i_mean = radians(run["mean_inclination_deg"]);
      EXPECT_EQ(run["mean_altitude_m"].front(), a_mean.front() - kEarthRadius);
      const double a = a_mean.front(), p = a * (1 - e_mean.front() * e_mean.front());
      const double n = std::sqrt(kEarthMu / (a * a * a));
      const double k = kEgm96J[2] * std::pow(kEgm96Radius / p, 2) * n;
      const double node_rate = -1.5 * k * std::cos(i_mean.front());
      const double s = std::sin(i_mean.front());
      const double perigee_rate = 0.75 * k * (4.0 - 5.0 * s * s);
      const double swing = 3.0 * kEgm96J[2] * kEgm96Radius * kEgm96Radius / a * s * s;
      const testing::LineFit node = testing::lineFit(t, unwrapped(run["mean_raan_deg"]));
      const testing::LineFit perigee = testing::lineFit(t, unwrapped(run["mean_arg_perigee_deg"]));
      std::printf(
          "e = %.3f, i = %.1f deg: a spread osc %.1f m (circular closed form %.1f m), mean %.3f m; "
          "e spread mean %.2e; i spread "
          "osc %.2e, mean %.2e rad; node %.6f deg/day (secular %.6f), residual %.2e rad; perigee "
          "%.5f deg/day (secular %.5f)\n",
          e, inc_deg, spread(a_osc), swing, spread(a_mean), spread(e_mean), spread(i_osc),
          spread(i_mean), node.slope * 86400 * kRadToDeg, node_rate * 86400 * kRadToDeg,
          node.worst_residual, perigee.slope * 86400 * kRadToDeg, perigee_rate * 86400 * kRadToDeg);
      if (e < 0.01) EXPECT_NEAR(spread(a_osc), swing, 0.01 * swing);  // (circular: e (a/r)^3 terms)
      EXPECT_LT(spread(a_mean), 3.0 * kEgm96J[2] * spread(a_osc));
      EXPECT_LT(spread(i_mean), 3.0 * kEgm96J[2] * spread(i_osc));
      EXPECT_LT(spread(e_mean), 1e-5);
      EXPECT_LT(node.worst_residual, 1e-6);
      EXPECT_NEAR(node.slope, node_rate, 4e-3 * std::abs(node_rate));
      if (e > 0.01) EXPECT_NEAR(perigee.slope, perigee_rate, 4e-3 * std::abs(perigee_rate));
    }
}

}  // namespace
}  // namespace tethys
