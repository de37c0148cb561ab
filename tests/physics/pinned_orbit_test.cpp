// A pinned first link in a perturbed field (docs/theory.md 11.7, T 63): its root follows the
// orbit integrated in the same environment as the bodies, so that a pinned run is the heavy-
// platform limit of a free one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"
#include "chain/workspace.hpp"
#include "mechanics/gravity.hpp"
#include "tethys/environment.hpp"
#include "tethys/invariants.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

// Exponential, Vallado's table 8-4 at 300 km: 2.418e-11 kg/m^3, scale height 53.628 km.
AtmosphereSpec exponentialAtmosphere() {
  AtmosphereSpec a;
  a.model = AtmosphereModel::kExponential;
  a.reference_density = 2.418e-11;
  a.reference_altitude = 300e3;
  a.scale_height = 53.628e3;
  return a;
}

// The Fig. 5 system at 28.5 deg with J2 (drag: J2-J4 and drag on both bodies and the tether),
// the tether attached at the station's centre of mass (so that the station's attitude does not
// take part), librating from 2 deg of pitch and 1 deg of roll; the station's mass and inertia
// scaled to `station_mass`. The tether is inextensible (no modes): its longitudinal vibration's
// frequency depends on the reduced mass, and over an orbit the phases of the pinned and the
// free run's would drift apart by (m / 2 M) omega t, 7 rad at 90 t, hiding the mass ratio.
SystemSpec perturbedStation(double station_mass, FirstLinkMode mode, bool drag) {
  SystemSpec s = testing::stss3(20000.0, 0, mode);
  s.orbit.inclination = 28.5 * kDegToRad;
  LinkSpec& station = s.links[0];
  station.rigid.inertia_cm *= station_mass / station.rigid.mass;
  station.rigid.mass = station_mass;
  station.rigid.center_of_mass.setZero();
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[2].rigid.center_of_mass.setZero();  // (nor the subsatellite's: its swing's frequency
                                              // would depend on the tension, like the modes')
  s.links[1].initial.pitch = 2.0 * kDegToRad;
  s.links[1].initial.roll = 1.0 * kDegToRad;
  s.environment.enabled = true;
  s.environment.gravity = GravityModel::kZonal;
  s.environment.zonal_degree = drag ? 4 : 2;
  if (drag) {
    s.environment.atmosphere = exponentialAtmosphere();
    // Cd A per mass the same for the station whatever its mass (the heavy-platform limit of
    // T 63 is at a fixed ballistic coefficient): 2.2 x 400 m^2 per 90 t.
    station.rigid.drag_cd = 2.2;
    station.rigid.drag_area = 400.0 * station_mass / 90000.0;
    s.links[1].tether.drag_cd = 2.2;
    s.links[1].tether.drag_diameter = 2e-3;
    s.links[2].rigid.drag_cd = 2.2;
    s.links[2].rigid.drag_area = 2.0;
  }
  return s;
}

struct Difference {
  double angle = 0.0;    // [deg] largest |pinned - free| of the tether's pitch and roll
  double tension = 0.0;  // [N] largest |pinned - free| of the base tension
  double amplitude = 0.0, mean_tension = 0.0;  // [deg], [N] the free run's
};

Difference pinnedAgainstFree(double station_mass, bool drag) {
  SimulationSpec sim;
  sim.output_interval = 10.0;
  sim.rtol = sim.atol = 1e-10;
  testing::Series runs[2];
  for (int i = 0; i < 2; ++i) {
    const Model model = compile(perturbedStation(
        station_mass, i == 0 ? FirstLinkMode::kPinned : FirstLinkMode::kFree, drag));
    EXPECT_EQ(model.pinned_orbit.present(), i == 0);
    sim.duration = model.orbit.period();
    runs[i] = testing::runSeries(model, initialState(model), sim);
    EXPECT_TRUE(runs[i].result.ok) << runs[i].result.error;
  }
  Difference d;
  const testing::Series &pinned = runs[0], &free = runs[1];
  const std::vector<double>& t = free["time_s"];
  EXPECT_EQ(pinned["time_s"].size(), t.size());
  for (size_t j = 0; j < t.size(); ++j) {
    for (const char* c : {"tether.pitch_deg", "tether.roll_deg"}) {
      d.angle = std::max(d.angle, std::abs(pinned[c][j] - free[c][j]));
      d.amplitude = std::max(d.amplitude, std::abs(free[c][j]));
    }
    const double T = free["tether.tension_base_n"][j];
    d.tension = std::max(d.tension, std::abs(pinned["tether.tension_base_n"][j] - T));
    d.mean_tension += T / static_cast<double>(t.size());
  }
  return d;
}

// Over one orbit, the pinned run and the free one of the same system differ by the platform's
// finite mass only: the tension by the reduced mass, about the mass ratio m / M (5.6e-3 at 90 t;
// measured 1.25 m / M of the mean tension), the angles far less (0.07 m / M of the amplitude),
// and both fall tenfold with a platform ten times heavier (measured 0.101 and 0.101). On the
// Kepler orbit the pinned root feels no J2 while the subsatellite does: the roll swung by 10 deg
// more than the free system's, whatever the platform's mass.
TEST(PinnedOrbit, HeavyPlatformPinnedAgreesWithFreeToTheMassRatio) {
  for (const bool drag : {false, true}) {
    const Difference light = pinnedAgainstFree(90000.0, drag);
    const Difference heavy = pinnedAgainstFree(900000.0, drag);
    const double ratio = 500.0 / 90000.0;
    std::printf(
        "%s: 90 t: libration %.3f deg, pinned - free %.3e deg, tension %.2f N differs by %.3e N; "
        "900 t: %.3e deg, %.3e N\n",
        drag ? "J2-J4 and drag" : "J2", light.amplitude, light.angle, light.mean_tension,
        light.tension, heavy.angle, heavy.tension);
    EXPECT_LT(light.angle, 0.2 * ratio * light.amplitude);
    EXPECT_LT(light.tension, 2.0 * ratio * light.mean_tension);
    EXPECT_NEAR(heavy.angle / light.angle, 0.1, 0.02);
    EXPECT_NEAR(heavy.tension / light.tension, 0.1, 0.02);
  }
}

// A lone body pinned feels its J2 as a free one does (T 63 with F_env = m a_J2 at the centre
// of mass, which is the origin here): the two fly the same orbit, to the integration error, over
// one orbit in which J2 moves the body some km from the Kepler orbit.
TEST(PinnedOrbit, LonePinnedBodyFliesTheFreeBodysOrbit) {
  SimulationSpec sim;
  sim.output_interval = 60.0;
  sim.rtol = sim.atol = 1e-11;
  testing::Series runs[2];
  for (int i = 0; i < 2; ++i) {
    SystemSpec s = testing::loneBody(400e3);
    s.orbit.first_link = i == 0 ? FirstLinkMode::kPinned : FirstLinkMode::kFree;
    s.orbit.inclination = 51.6 * kDegToRad;
    s.environment.enabled = true;
    s.environment.gravity = GravityModel::kZonal;
    s.environment.zonal_degree = 4;
    const Model model = compile(s);
    sim.duration = model.orbit.period();
    runs[i] = testing::runSeries(model, initialState(model), sim);
    ASSERT_TRUE(runs[i].result.ok) << runs[i].result.error;
  }
  double dh = 0.0, dlat = 0.0, dsma = 0.0, sma_swing = 0.0;
  const std::vector<double>& a_free = runs[1]["osc_semi_major_axis_m"];
  for (size_t j = 0; j < runs[0]["time_s"].size(); ++j) {
    dh = std::max(dh, std::abs(runs[0]["cm_altitude_m"][j] - runs[1]["cm_altitude_m"][j]));
    dlat = std::max(dlat, std::abs(runs[0]["cm_latitude_deg"][j] - runs[1]["cm_latitude_deg"][j]));
    dsma = std::max(dsma, std::abs(runs[0]["osc_semi_major_axis_m"][j] - a_free[j]));
    sma_swing = std::max(sma_swing, std::abs(a_free[j] - a_free[0]));
  }
  std::printf(
      "pinned - free over one orbit: height %.3e m, latitude %.3e deg, osculating a %.3e m "
      "(J2-J4 swing it by %.0f m)\n",
      dh, dlat, dsma, sma_swing);
  EXPECT_GT(sma_swing, 1e3);  // the field is far from the point mass's
  EXPECT_LT(dh, 1e-3);
  EXPECT_LT(dlat, 1e-8);
  EXPECT_LT(dsma, 1e-3);
}

// The block's derivative (T 63): the deviation's rate is its velocity, its acceleration the
// root's, -mu D/|D|^3 + F_env,0 / m_0, less the reference orbit's; checked at a state 2 km and
// 1 m/s off the reference, with the zonal field formed independently at the station's centre of
// mass and the drag of its ballistic coefficient.
TEST(PinnedOrbit, DeviationRateIsTheRootsAccelerationLessTheReferences) {
  const Model model = compile(perturbedStation(90000.0, FirstLinkMode::kPinned, true));
  const PinnedOrbitLayout& pin = model.pinned_orbit;
  ASSERT_TRUE(pin.present());
  EXPECT_EQ(model.reference.position.start, pin.velocity.end());
  VecX y = initialState(model);
  const Vec3 dr(1200.0, -800.0, 1400.0), dv(0.6, -0.3, 0.7);
  Vec3::Map(pin.position.of(y.data())) = dr;
  Vec3::Map(pin.velocity.of(y.data())) = dv;
  VecX ydot(model.stateSize());
  Workspace ws(model);
  const double t = 100.0;
  ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
  const OrbitState ref = model.orbit.at(t);
  const Vec3 D = ref.r + dr, V = ref.v + dv;
  EXPECT_NEAR((ws.data().links[0].D - D).norm(), 0.0, 1e-8);
  // The station's centre of mass is its origin; its velocity there is V (no offset).
  const Vec3 zonal = detail::zonalField(model.environment, D).acceleration;
  const Vec3 a_point = -model.orbit.mu() / std::pow(D.norm(), 3) * D;
  const detail::LinkCache& c = ws.data().links[0];
  const Vec3 drag = c.environment.force - 90000.0 * zonal;
  // The drag opposes the wind of the co-rotating atmosphere, v - omega_E k x r.
  const Vec3 wind = V - kEarthRotationRate * model.environment.pole_P.cross(D);
  EXPECT_LT(drag.normalized().dot(wind.normalized()), -1.0 + 1e-12);
  const Vec3 expected = a_point + zonal + drag / 90000.0 - ref.a;
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(pin.position.of(ydot.data())[i], dv[i]);
    EXPECT_NEAR(pin.velocity.of(ydot.data())[i], expected[i], 1e-12 * ref.a.norm());
  }
  // The chain hangs from the root: joint 0's acceleration bias is the root's acceleration.
  EXPECT_NEAR((c.gamma - (expected + ref.a)).norm(), 0.0, 1e-12 * ref.a.norm());
  EXPECT_EQ(energyCheck(model), EnergyCheck::kNone);
}

}  // namespace
}  // namespace tethys
