// The end of a run at reentry (SimulationSpec::reentry_altitude): a lone body on an elliptic
// orbit whose perigee is below the reentry altitude, from apogee. Without an environment the
// altitude is over the equatorial sphere, r - R_E, so the crossing time is Kepler's: with
// r* = R_E + h*, the eccentric anomaly on the way down E* = 2 pi - acos((1 - r*/a) / e),
// M* = E* - e sin E*, t* = (M* - pi) / n from apogee (M = pi).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "tethys/model.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

constexpr double kPerigeeAltitude = 50e3, kApogeeAltitude = 600e3;  // [m]

SystemSpec fallingBody(double true_anomaly) {
  SystemSpec s = testing::loneBody(400e3);
  const double rp = kEarthRadius + kPerigeeAltitude, ra = kEarthRadius + kApogeeAltitude;
  s.orbit.semi_major_axis = 0.5 * (rp + ra);
  s.orbit.eccentricity = (ra - rp) / (ra + rp);
  s.orbit.true_anomaly = true_anomaly;
  s.orbit.first_link = FirstLinkMode::kFree;
  return s;
}

TEST(Reentry, EndsTheRunWhereKeplerCrossesTheAltitude) {
  const SystemSpec spec = fallingBody(kPi);
  const Model model = compile(spec);
  SimulationSpec sim;
  sim.duration = model.orbit.period();
  sim.output_interval = 60.0;
  sim.method = IntegratorMethod::kExplicit;
  sim.rtol = sim.atol = 1e-12;
  int outputs = 0;
  double last_output = -1.0;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double*) {
    ++outputs;
    last_output = t;
    return true;
  };
  const SimulationResult r = simulate(model, sim, initialState(model), cb);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(r.reentered);
  EXPECT_FALSE(r.stopped_early);  // (no callback asked it to stop)
  const double a = spec.orbit.semi_major_axis, e = spec.orbit.eccentricity;
  const double r_star = kEarthRadius + sim.reentry_altitude;
  const double E = 2.0 * kPi - std::acos((1.0 - r_star / a) / e);
  const double t_star = (E - e * std::sin(E) - kPi) / std::sqrt(spec.orbit.mu / (a * a * a));
  std::printf("reentry at t = %.9f s, Kepler's %.9f s (difference %.2e s), altitude %.6f m\n",
              r.reentry_time, t_star, r.reentry_time - t_star, r.reentry_altitude);
  // The dense output of a run at rtol 1e-12 places the body to about 1e-12 of its radius (7 um),
  // a few nanoseconds at the crossing's radial speed (km/s); measured 4e-10 s.
  EXPECT_NEAR(r.reentry_time, t_star, 1e-8);
  EXPECT_NEAR(r.reentry_altitude, sim.reentry_altitude, 1e-3);
  EXPECT_TRUE(std::isnan(r.reentry_latitude));  // no environment: no Earth orientation
  // The outputs end there: the grid's up to it, then one at it.
  EXPECT_EQ(last_output, r.reentry_time);
  EXPECT_EQ(outputs, static_cast<int>(std::ceil(t_star / sim.output_interval)) + 1);
  EXPECT_EQ(r.t_last_output, r.reentry_time);
}

TEST(Reentry, ARunThatStartsBelowIsRefused) {
  const Model model = compile(fallingBody(0.0));  // at perigee, 50 km
  SimulationSpec sim;
  sim.duration = 100.0;
  const SimulationResult r = simulate(model, sim, initialState(model), {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("not above the reentry altitude"), std::string::npos) << r.error;
  sim.reentry_altitude = 0.0;  // never: the orbit goes on through the Earth's sphere
  EXPECT_TRUE(simulate(model, sim, initialState(model), {}).ok);
}

}  // namespace
}  // namespace tethys
