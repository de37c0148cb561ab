// The space environment (docs/theory.md 11): the Earth's orientation and frames against closed
// forms and independent formulations, the zonal field against its own potential and the
// textbook formulas, the distributed forces along a tether against the gradient of their
// potential, and the orbit of a lone body under J2 against the secular rates of the node and the
// perigee.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/invariant_record.hpp"
#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/run_series.hpp"
#include "chain/workspace.hpp"
#include "environment/environment_forces.hpp"
#include "mechanics/gravity.hpp"
#include "tethys/environment.hpp"
#include "tethys/invariants.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

// An exponential atmosphere with Vallado's values at 300 km (table 8-4): 2.418e-11 kg/m^3 and a
// 53.628 km scale height.
AtmosphereSpec atmosphereAt300km(bool corotating) {
  AtmosphereSpec a;
  a.model = AtmosphereModel::kExponential;
  a.reference_density = 2.418e-11;
  a.reference_altitude = 300e3;
  a.scale_height = 53.628e3;
  a.corotating = corotating;
  return a;
}

EnvironmentModel zonalEarth(int degree, const Vec3& pole = Vec3::UnitZ()) {
  EnvironmentModel env;
  env.enabled = true;
  env.zonal_degree = degree;
  env.pole_P = pole.normalized();
  return env;
}

// The epoch: J2000.0 is JD 2451545.0; the IAU 1982 GMST there is 67310.54841 s (its constant
// term, 280.46061837 deg); against the IERS 2010 form GMST = ERA + (0.014506 + 4612.156534 t +
// 1.3915817 t^2) arcsec (eq. 5.32, t in centuries, TT taken as UT1: 1e-4 arcsec) with the Earth
// rotation angle ERA = 2 pi (0.7790572732640 + 1.00273781191135448 Du), the two theories agree
// to well below 0.1 arcsec over 1990-2030.
TEST(Environment, EpochsAndSiderealTime) {
  double jd = 0.0;
  ASSERT_TRUE(parseEpoch("2000-01-01T12:00:00Z", jd));
  EXPECT_DOUBLE_EQ(jd, 2451545.0);
  ASSERT_TRUE(parseEpoch("2026-12-17T06:30:15.25Z", jd));
  // 2000-01-01 0h is JD 2451544.5; to 2026-12-17 0h: 26 years of 365 days, 7 leap days (2000 to
  // 2024) and 350 days of 2026, 9847 days.
  EXPECT_NEAR(jd, 2451544.5 + 9847.0 + (6.5 * 3600.0 + 15.25) / 86400.0, 1e-9);
  EXPECT_NEAR(greenwichMeanSiderealAngle(2451545.0) * kRadToDeg, 280.46061837, 1e-8);
  for (const char* epoch : {"1990-03-20T00:00:00Z", "2010-07-01T06:00:00Z", "2026-12-17T18:45:00Z",
                            "2030-12-31T23:59:59Z"}) {
    ASSERT_TRUE(parseEpoch(epoch, jd));
    const double du = jd - 2451545.0, t = du / 36525.0;
    const double era = 2.0 * kPi * std::fmod(0.7790572732640 + 1.00273781191135448 * du, 1.0);
    const double arcsec = 0.014506 + 4612.156534 * t + 1.3915817 * t * t;
    const double gmst2006 = era + arcsec * kDegToRad / 3600.0;
    const double diff = std::remainder(greenwichMeanSiderealAngle(jd) - gmst2006, 2.0 * kPi);
    EXPECT_LT(std::abs(diff) * kRadToDeg * 3600.0, 0.1) << epoch;
  }
  for (const char* bad :
       {"2000-01-01", "2000-01-01T12:00:00", "2000-13-01T00:00:00Z", "2001-02-29T00:00:00Z",
        "2000-01-01T24:00:00Z", "1899-12-31T00:00:00Z", "2000-01-01T12:00:00.Z",
        "2000-01-01T12:00:00Zjunk", " 2000-01-01T12:00:00Z", "2000-1-01T12:00:00Z"})
    EXPECT_FALSE(parseEpoch(bad, jd)) << bad;
  EXPECT_TRUE(parseEpoch("2000-02-29T00:00:00Z", jd));  // 2000 is a leap year
}

// The Sun's direction (T 38's ephemeris) in the ECI of the mean equator and equinox of date: at
// the March equinoxes (the US Naval Observatory's instants, to the minute: 2000-03-20 07:35,
// 2024-03-20 03:06, 2025-03-20 09:01, 2026-03-20 14:46 UTC) its right ascension and declination
// are zero to the formula's 0.01 deg plus nutation and aberration (0.005 and 0.006 deg) and the
// minute's rounding (7e-4 deg). Referred to J2000's equinox instead, the 2026 one was 0.36 deg off.
TEST(Environment, SunIsAtTheEquinoxOfDateAtTheMarchEquinoxes) {
  for (const char* epoch : {"2000-03-20T07:35:00Z", "2024-03-20T03:06:00Z", "2025-03-20T09:01:00Z",
                            "2026-03-20T14:46:00Z"}) {
    double jd = 0.0;
    ASSERT_TRUE(parseEpoch(epoch, jd));
    const Vec3 sun = sunDirectionEci(jd);
    const double ra = std::atan2(sun.y(), sun.x()) / kDegToRad;
    const double dec = std::asin(sun.z()) / kDegToRad;
    std::printf("%s: right ascension %.4f deg, declination %.4f deg\n", epoch, ra, dec);
    EXPECT_LT(std::abs(ra), 0.02) << epoch;
    EXPECT_LT(std::abs(dec), 0.02) << epoch;
  }
}

// Geodetic coordinates round-trip through the ellipsoid's closed form
// r = ((N + h) cos(lat) cos(lon), (N + h) cos(lat) sin(lon), (N (1 - e^2) + h) sin(lat)).
TEST(Environment, GeodeticCoordinatesInvertTheEllipsoid) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = kEarthRadius, f = kWgs84Flattening, e2 = f * (2.0 - f);
  for (int i = 0; i < 200; ++i) {
    const double lat = (i == 0 ? 1.0 : u(rng)) * 0.5 * kPi, lon = u(rng) * kPi;
    const double h = (i % 2 ? 1e6 : 3e5) * (1.0 + u(rng));
    const double N = a / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
    const Vec3 r((N + h) * std::cos(lat) * std::cos(lon), (N + h) * std::cos(lat) * std::sin(lon),
                 (N * (1.0 - e2) + h) * std::sin(lat));
    const Geodetic g = geodeticFromEcef(r);
    EXPECT_NEAR(g.latitude, lat, 1e-12);
    if (std::abs(lat) < 0.5 * kPi - 1e-9)
      EXPECT_NEAR(std::remainder(g.longitude - lon, 2 * kPi), 0.0, 1e-12);
    EXPECT_NEAR(g.altitude, h, 1e-6);
  }
}

TEST(Environment, ElementsInvertKeplerToCartesian) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const double a = kEarthRadius + 3e5 + 3e7 * u(rng), e = 0.001 + 0.5 * u(rng);
    const double inc = 0.01 + 3.1 * u(rng), raan = 6.2 * u(rng), argp = 6.2 * u(rng);
    const double nu = 6.2 * u(rng) - 3.1;
    Vec3 r, v;
    keplerToCartesian(kEarthMu, a, e, inc, raan, argp, nu, r, v);
    const OrbitalElements el = elementsFromCartesian(kEarthMu, r, v);
    EXPECT_NEAR(el.semi_major_axis / a, 1.0, 1e-12);
    EXPECT_NEAR(el.eccentricity, e, 1e-12);
    EXPECT_NEAR(el.inclination, inc, 1e-12);
    EXPECT_NEAR(std::remainder(el.raan - raan, 2 * kPi), 0.0, 1e-10);
    EXPECT_NEAR(std::remainder(el.arg_perigee - argp, 2 * kPi), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(el.true_anomaly - nu, 2 * kPi), 0.0, 1e-9);
  }
}

// The zonal field (T 33): the acceleration is minus the gradient of the potential (central
// differences, relative 1e-7), the potential is harmonic (its Laplacian, by second differences,
// is 1e-6 of its second derivatives' scale), and J2 alone reproduces the textbook components
// (Vallado eq. 8-28): a_x = -3/2 J2 mu R^2 x / r^5 (1 - 5 z^2/r^2), a_z = -3/2 J2 mu R^2 z / r^5
// (3 - 5 z^2/r^2), with a tilted pole as well (the field turns with it).
TEST(Environment, ZonalFieldIsTheGradientOfItsPotential) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int degree = 2; degree <= 4; ++degree)
    for (int i = 0; i < 20; ++i) {
      const double pole_x = 0.3 * u(rng), pole_y = 0.2 * u(rng);
      const EnvironmentModel env = zonalEarth(degree, Vec3(pole_x, pole_y, 1.0));
      const double radius = kEarthRadius + 3e5 + 1e6 * (1.0 + u(rng));
      const Vec3 r = radius * testing::drawVec3([&] { return u(rng); }).normalized();
      const detail::ZonalField z = detail::zonalField(env, r);
      // (Steps of 1 km: the potential, ~5e4 J/kg, rounds to ~1e-12 J/kg, which shorter steps'
      // second differences would see; their truncation stays at 1e-6 of the second derivatives.)
      const double h = 1e3;
      Vec3 grad;
      double laplacian = 0.0, scale = 0.0;
      for (int k = 0; k < 3; ++k) {
        const Vec3 dr = h * Vec3::Unit(k);
        const double up = detail::zonalField(env, r + dr).potential;
        const double down = detail::zonalField(env, r - dr).potential;
        grad[k] = (up - down) / (2.0 * h);
        laplacian += (up - 2.0 * z.potential + down) / (h * h);
        scale += std::abs(up - 2.0 * z.potential + down) / (h * h);
      }
      EXPECT_LT((z.acceleration + grad).norm(), 1e-7 * z.acceleration.norm()) << degree;
      EXPECT_LT(std::abs(laplacian), 1e-5 * scale) << degree;
    }
  const EnvironmentModel j2 = zonalEarth(2);
  const double J2 = kEgm96J[2], R = kEgm96Radius, mu = kEarthMu;
  for (int i = 0; i < 20; ++i) {
    const Vec3 r = 7e6 * testing::drawVec3([&] { return u(rng); }).normalized();
    const double rn = r.norm(), z2 = r.z() * r.z() / (rn * rn);
    const double c = -1.5 * J2 * mu * R * R / std::pow(rn, 5);
    const Vec3 expected(c * r.x() * (1 - 5 * z2), c * r.y() * (1 - 5 * z2),
                        c * r.z() * (3 - 5 * z2));
    EXPECT_LT((detail::zonalField(j2, r).acceleration - expected).norm(), 1e-12 * expected.norm());
  }
}

// A tether's environment forces (T 35) are the generalized forces of its potential: each entry
// of the h they add is minus the derivative of the potential they return in the coordinate it
// is conjugate to (D, the two angles, every modal coordinate), by central differences; random
// tethers of 1 to 3 modes per direction, deflected, with a tilted pole. Rigid bodies likewise
// (D and the attitude's small rotations, whose conjugates are the body-axis torques).
TEST(Environment, TetherForcesAreTheGradientOfTheirPotential) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 9; ++trial) {
    SystemSpec spec = testing::constantChain(rng, 3, 1 + trial % 3);
    spec.environment.enabled = true;
    spec.environment.gravity = GravityModel::kZonal;
    spec.environment.zonal_degree = 4;
    spec.orbit.inclination = 0.9;
    spec.orbit.raan = 0.4;
    const Model model = compile(spec);
    VecX y = testing::randomState(model, rng);
    const LinkModel& lm = model.links[1];
    const int nf = lm.tether.modal().nf();
    double* coords = lm.layout.coordinates().of(y.data());
    for (int j = 0; j < nf; ++j) coords[2 + j] = 0.02 * lm.tether.length0 * u(rng);
    // The tether's potential and forces at y, its coordinates shifted by dq (index i: 0-2 D via
    // the state of the first link's position, 3-4 the angles, then delta).
    auto evaluate = [&](const VecX& state, VecX* h) {
      Workspace ws(model);
      computePositions(model, ws, 0.0, state.data());
      computeVelocities(model, ws, state.data());
      detail::LinkCache& c = ws.data().links[1];
      c.h.setZero();
      const detail::LinkEnvironment e = detail::tetherEnvironment(
          model.environment, EnvironmentInstant(), lm.tether, c, c.tether, nullptr, c);
      if (h) *h = c.h;
      return e.potential;
    };
    VecX h;
    evaluate(y, &h);
    for (int i = 3; i < 5 + nf; ++i) {
      // (V ~ 1e6 J rounds to ~1e-9 J: steps of 1e-4 rad and 1e-2 m keep that below 1e-5 N.)
      const double step = i < 5 ? 1e-4 : 1e-2;
      VecX up = y, down = y;
      up[lm.layout.coordinates().start + (i - 3)] += step;
      down[lm.layout.coordinates().start + (i - 3)] -= step;
      const double dV = (evaluate(up, nullptr) - evaluate(down, nullptr)) / (2.0 * step);
      EXPECT_NEAR(h[i], -dV, 1e-6 * h.norm() + 1e-12) << "trial " << trial << " coordinate " << i;
    }
  }
}

// A lone body in a J2 field: its node and perigee drift at the first-order secular rates
// (Vallado eqs. 9-41, 9-42; Brouwer 1959) dRAAN/dt = -3/2 n J2 (R/p)^2 cos i and
// dargp/dt = 3/4 n J2 (R/p)^2 (4 - 5 sin^2 i). Fitted by least squares over one day of 60 s
// samples of the osculating elements (which the short-period terms, of amplitude J2 (R/p)^2 ~
// 1e-3 rad, would otherwise dominate), within 1 % for two inclinations.
TEST(Environment, J2TurnsTheNodeAndThePerigeeAtTheSecularRates) {
  for (const double inc_deg : {28.5, 97.0}) {
    const SystemSpec spec = testing::loneBodyUnderJ2(0.02, inc_deg * kDegToRad);
    const Model model = compile(spec);
    SimulationSpec sim;
    sim.duration = 86400.0;
    sim.output_interval = 60.0;
    sim.rtol = sim.atol = 1e-11;
    Workspace ws(model);
    std::vector<double> t, raan, argp;
    SimulationCallbacks cb;
    cb.output = [&](double time, const double* y) {
      VecX ydot(model.stateSize());
      evaluateDerivative(model, ws, time, y, ydot.data());
      const Invariants inv = computeInvariants(model, ws);
      const OrbitalElements el = elementsFromCartesian(
          model.orbit.mu(), model.eci_from_P * inv.r_cm, model.eci_from_P * inv.v_cm);
      const double unwrap_raan =
          raan.empty() ? el.raan : raan.back() + std::remainder(el.raan - raan.back(), 2 * kPi);
      const double unwrap_argp =
          argp.empty() ? el.arg_perigee
                       : argp.back() + std::remainder(el.arg_perigee - argp.back(), 2 * kPi);
      t.push_back(time);
      raan.push_back(unwrap_raan);
      argp.push_back(unwrap_argp);
      return true;
    };
    const SimulationResult r = simulate(model, sim, initialState(model), cb);
    ASSERT_TRUE(r.ok) << r.error;
    auto slope = [&](const std::vector<double>& v) { return testing::lineFit(t, v).slope; };
    const double a = spec.orbit.semi_major_axis, e = spec.orbit.eccentricity;
    const double n = std::sqrt(kEarthMu / (a * a * a)), p = a * (1 - e * e);
    const double k = kEgm96J[2] * std::pow(kEgm96Radius / p, 2) * n;
    const double inc = spec.orbit.inclination;
    const double raan_rate = -1.5 * k * std::cos(inc);
    const double argp_rate = 0.75 * k * (4.0 - 5.0 * std::sin(inc) * std::sin(inc));
    std::printf(
        "i = %.1f deg: node %.6f deg/day (theory %.6f), perigee %.6f deg/day (theory %.6f)\n",
        inc_deg, slope(raan) * 86400 * kRadToDeg, raan_rate * 86400 * kRadToDeg,
        slope(argp) * 86400 * kRadToDeg, argp_rate * 86400 * kRadToDeg);
    EXPECT_NEAR(slope(raan), raan_rate, 0.01 * std::abs(raan_rate)) << inc_deg;
    EXPECT_NEAR(slope(argp), argp_rate, 0.01 * std::abs(argp_rate)) << inc_deg;
  }
}

// The libration under J2, changed as theory says: a free dumbbell (a rigid 2 km rod between the
// station and a 500 kg subsatellite, joints at their centres of mass) on a circular equatorial
// orbit. There the field is central, U(r) = -mu/r - mu J2 R^2 / (2 r^3), and in the frame
// turning at the orbit's rate W^2 = U'/r the tidal potential of an in-plane offset (x radial) is
// (U'' - U'/r) x^2 / 2: the pitch libration's w^2 = U'/r - U'' (3 n^2 for the point mass), so
// with k = J2 (R/r)^2: W^2 = mu/r^3 (1 + 1.5 k), w^2 = 3 mu/r^3 (1 + 2.5 k), and J2 raises w/W by
// sqrt((1 + 2.5 k)/(1 + 1.5 k)), 4.95e-4 at 289 km. Each run starts on its circular orbit (with
// J2 the Kepler velocity raised to sqrt(r U')); the period from the pitch's zero crossings over
// 5 orbits of 1 s outputs. The ratio of w/W with J2 to w/W without it is the closed form's to 1 %
// of the shift (w/W itself is 3.1e-4 below sqrt(3) in both: the dumbbell's unequal masses give
// the libration a first-order finite-length term, l/r = 3e-4, which J2 leaves alone).
TEST(Environment, J2ShiftsThePitchLibrationByTheClosedForm) {
  const double r = kEarthRadius + 289e3, mu = kEarthMu;
  const double k = kEgm96J[2] * std::pow(kEgm96Radius / r, 2);
  auto ratio = [&](bool zonal) {
    SystemSpec s = testing::stss3(2000.0, 0, FirstLinkMode::kFree);
    s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
    s.links[2].rigid.center_of_mass = Vec3::Zero();
    for (LinkSpec& l : s.links) l.initial = LinkInitial();
    s.links[1].initial.pitch = 0.5 * kDegToRad;
    s.environment.enabled = true;
    if (zonal) {
      s.environment.gravity = GravityModel::kZonal;
      s.environment.zonal_degree = 2;
    }
    const Model model = compile(s);
    const double kk = zonal ? k : 0.0;
    VecX y = initialState(model);
    y[model.links[0].layout.root_velocity.start + 1] +=
        std::sqrt(mu / r * (1.0 + 1.5 * kk)) - std::sqrt(mu / r);  // sqrt(r U'(r)) along-track
    const double W = std::sqrt(mu / (r * r * r) * (1.0 + 1.5 * kk));
    SimulationSpec sim;
    sim.duration = 5.0 * 2.0 * kPi / W;
    sim.output_interval = 1.0;
    sim.rtol = sim.atol = 1e-11;
    const testing::Series ser = testing::runSeries(model, y, sim);
    EXPECT_TRUE(ser.result.ok) << ser.result.error;
    return 2.0 * kPi / W / testing::meanPeriod(ser["time_s"], ser["tether.pitch_deg"]);
  };
  const double with_j2 = ratio(true), point_mass = ratio(false);
  const double shift = with_j2 / point_mass - 1.0;
  const double closed = std::sqrt((1.0 + 2.5 * k) / (1.0 + 1.5 * k)) - 1.0;
  std::printf(
      "pitch libration / orbital rate: %.7f with J2, %.7f without; J2's shift %.4e "
      "(closed form %.4e)\n",
      with_j2, point_mass, shift, closed);
  EXPECT_NEAR(shift, closed, 0.01 * closed);
}

// The zonal terms along tethers are conservative (T 35 is the gradient of the quadrature's own
// potential): BICEPS (two 200 kg bodies, 1 km of tether, 2 modes per direction) with a free
// first link, J2 to J4 and an inclined orbit, over one orbit with librating, vibrating tethers.
// Its energy, with the zonal potential, is conserved to 1e-8 of that potential's swing over the
// orbit (the floor of the free first link, 1e-7 J, is 3e-9 of it; measured 1.7e-4 J, 8e-12),
// and a smooth deployment to 1.5 km over 3000 s closes its energy balance with the l
// equation's zonal share (T 36) to 1e-6 of the reel's work (measured 2.4e-5 J of 229 J; the
// share is rho phi_J ~ 150 N at the root, so a missing term would leave 1e5 J).
TEST(Environment, ZonalGravityAlongTethersConservesEnergy) {
  for (const bool deploying : {false, true}) {
    SystemSpec s = testing::biceps(1000.0, 2, FirstLinkMode::kFree);
    s.links[1].tether.damping = 0.0;
    if (deploying) s.links[1].tether.length = Profile::smooth(1000.0, 1500.0, 3000.0);
    for (LinkSpec& l : s.links) {
      l.initial.pitch = 10.0 * kDegToRad;
      l.initial.roll = 5.0 * kDegToRad;
    }
    s.links[1].initial.in_plane = {0.5, 0.1};
    s.links[1].initial.longitudinal_equilibrium = true;
    s.orbit.inclination = 51.6 * kDegToRad;
    s.environment.enabled = true;
    s.environment.gravity = GravityModel::kZonal;
    s.environment.zonal_degree = 4;
    const Model model = compile(s);
    EXPECT_EQ(energyCheck(model), deploying ? EnergyCheck::kEnergyBalance : EnergyCheck::kEnergy);
    SimulationSpec sim;
    sim.duration = deploying ? 3000.0 : model.orbit.period();
    sim.output_interval = 0.5;
    sim.rtol = sim.atol = 1e-11;
    testing::InvariantRecord rec;
    double low = 1e300, high = -1e300;  // the zonal potential's range [J]
    const SimulationResult r =
        testing::recordRun(model, sim, rec, {}, [&](const Workspace& ws, const double*) {
          double V = 0.0;
          for (const LinkCache& c : ws.data().links) V += c.environment.potential;
          low = std::min(low, V);
          high = std::max(high, V);
        });
    ASSERT_TRUE(r.ok) << r.error;
    const testing::InvariantRecord::Balance b = rec.balance(sim.output_interval);
    std::printf(
        "%s: zonal potential swing %.4g J, reel work %.4g J (scale %.4g J), energy "
        "residual %.3g J; angular momentum %.2e\n",
        deploying ? "deploying" : "constant length", high - low, b.work, b.scale, b.residual,
        rec.angmom_drift);
    EXPECT_GT(high - low, 1e5);
    EXPECT_LT(rec.mass_change, 1e-14);
    if (deploying) {
      EXPECT_LT(b.residual, 1e-6 * b.scale);
    } else {
      EXPECT_LT(b.residual, 1e-8 * (high - low));
    }
  }
}

// A lone body's drag (T 39) in an exponential atmosphere of 2.418e-11 kg/m^3 at 300 km with a
// 53.628 km scale height (Vallado's table 8-4 there), on a circular equatorial orbit at 300 km,
// Cd A / m = 0.022 m^2/kg: the semi-major axis decays at the rate of the orbit-averaged
// equations, da/dt = -rho (Cd A / m) sqrt(mu a) (King-Hele; Vallado eq. 9-49 with e = 0), fitted
// over 4 orbits against the formula at the mean semi-major axis of the fit (within 1 %). In the
// co-rotating atmosphere the wind is omega_E r along-track, and the rate is (1 - omega_E r /
// v)^2 times that (the drag is quadratic in the relative speed): 0.8779 at 300 km.
TEST(Environment, DragDecaysALoneBodyAtTheOrbitAveragedRate) {
  double rates[2] = {0.0, 0.0};
  for (const bool corotating : {false, true}) {
    SystemSpec spec = testing::loneBody(300e3);
    spec.environment.enabled = true;
    spec.environment.atmosphere = atmosphereAt300km(corotating);
    const AtmosphereSpec& a = spec.environment.atmosphere;
    spec.links[0].rigid.drag_cd = 2.2;
    spec.links[0].rigid.drag_area = 10.0;  // Cd A / m = 0.022 m^2/kg (1000 kg)
    const Model model = compile(spec);
    EXPECT_EQ(energyCheck(model), EnergyCheck::kEnergyBalance);
    SimulationSpec sim;
    sim.duration = 4.0 * model.orbit.period();
    sim.output_interval = 30.0;
    sim.rtol = sim.atol = 1e-11;
    Workspace ws(model);
    std::vector<double> t, sma;
    SimulationCallbacks cb;
    cb.output = [&](double time, const double* y) {
      VecX ydot(model.stateSize());
      evaluateDerivative(model, ws, time, y, ydot.data());
      const Invariants inv = computeInvariants(model, ws);
      t.push_back(time);
      sma.push_back(elementsFromCartesian(model.orbit.mu(), inv.r_cm, inv.v_cm).semi_major_axis);
      return true;
    };
    ASSERT_TRUE(simulate(model, sim, initialState(model), cb).ok);
    double st = 0, sa = 0, stt = 0, sta = 0;
    const double n = static_cast<double>(t.size());
    for (size_t i = 0; i < t.size(); ++i) {
      st += t[i], sa += sma[i], stt += t[i] * t[i], sta += t[i] * sma[i];
    }
    const double slope = (n * sta - st * sa) / (n * stt - st * st), a_mean = sa / n;
    const double rho = a.reference_density *
                       std::exp(-(a_mean - kEarthRadius - a.reference_altitude) / a.scale_height);
    double expected = -rho * 0.022 * std::sqrt(kEarthMu * a_mean);
    const double v = std::sqrt(kEarthMu / a_mean);
    const double factor = std::pow(1.0 - kEarthRotationRate * a_mean / v, 2);
    if (corotating) expected *= factor;
    std::printf("%s: da/dt %.6g m/s (orbit-averaged formula %.6g), factor %.4f\n",
                corotating ? "co-rotating" : "at rest", slope, expected, factor);
    EXPECT_NEAR(slope, expected, 0.01 * std::abs(expected));
    rates[corotating ? 1 : 0] = slope;
  }
  EXPECT_LT(rates[1], 0.0);
}

// The drag along a straight tether hanging along the local vertical below a pinned platform
// (no modes: a rigid rod turning with the orbital frame; equatorial orbit, the atmosphere at
// rest, exponential): each point moves along-track at (r0 + x) n, normal to the tether, so
// f(x) = -1/2 rho0 e^(-(h(x) - h0)/H) Cd d n^2 (r0 + x)^2 along-track, and its resultant and
// moment about the root are the closed forms sum_k c_k I_k with I_k = int_0^l x^k e^(-x/H) dx
// (integrated by parts). The quadrature of T 35 (four nodes) against them, within 1e-6.
TEST(Environment, TetherDragMatchesItsClosedFormIntegrals) {
  SystemSpec spec = testing::stss3(20000.0, 0, FirstLinkMode::kPinned);
  spec.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  spec.links[1].tether.drag_cd = 2.2;
  spec.links[1].tether.drag_diameter = 2e-3;
  for (LinkSpec& l : spec.links) l.initial = LinkInitial();
  spec.environment.enabled = true;
  spec.environment.atmosphere = atmosphereAt300km(false);
  const AtmosphereSpec& a = spec.environment.atmosphere;
  const Model model = compile(spec);
  const VecX y = initialState(model);
  Workspace ws(model);
  computePositions(model, ws, 0.0, y.data());
  computeVelocities(model, ws, y.data());
  detail::LinkCache& c = ws.data().links[1];
  c.h.setZero();
  detail::tetherEnvironment(model.environment, ws.data().environment, model.links[1].tether, c,
                            c.tether, nullptr, c);
  // Closed forms (P axes: x radial, y along-track at t = 0).
  const double r0 = ws.data().links[1].D.norm(), n = model.orbit.meanMotion(), l = 20000.0;
  const double H = a.scale_height, E = std::exp(-l / H);
  const double I0 = H * (1 - E), I1 = H * H * (1 - E) - H * l * E;
  const double I2 = 2 * std::pow(H, 3) * (1 - E) - E * (H * l * l + 2 * H * H * l);
  const double I3 = 6 * std::pow(H, 4) * (1 - E) -
                    E * (H * std::pow(l, 3) + 3 * H * H * l * l + 6 * std::pow(H, 3) * l);
  const double rho_root = a.reference_density * std::exp(-(r0 - kEarthRadius - 300e3) / H);
  const double k = -0.5 * rho_root * 2.2 * 2e-3 * n * n;
  const double force = k * (r0 * r0 * I0 + 2 * r0 * I1 + I2);
  const double moment = k * (r0 * r0 * I1 + 2 * r0 * I2 + I3);
  std::printf("drag %.10g N (closed form %.10g), moment about the root %.10g N m (%.10g)\n", c.h[1],
              force, c.h[3], moment);
  EXPECT_NEAR(c.h[1], force, 1e-6 * std::abs(force));
  EXPECT_NEAR(c.h[3], moment, 1e-6 * std::abs(moment));
  EXPECT_LT(std::abs(c.h[0]) + std::abs(c.h[2]), 1e-9 * std::abs(force));
}

// The energy balance with drag (T 39, T 40) on every body and along the tether, the zonal terms
// and the Harris-Priester atmosphere at 289 km (51.6 deg, the bulge's apex from the epoch's Sun):
// BICEPS with a free first link over one orbit. dE/dt = P_drag with P_drag = sum f . Rdot at the
// nodes and at the bodies' centres of mass, the power of exactly the generalized forces of
// T 35 (the material velocity is dR/dv v + T s ldot): the residual (Simpson over 0.5 s) is a
// few 1e-9 of the drag's work.
TEST(Environment, DragBalancesTheEnergy) {
  SystemSpec s = testing::biceps(2000.0, 1, FirstLinkMode::kFree);
  s.links[1].tether.damping = 0.0;
  for (LinkSpec& l : s.links) l.initial.pitch = 10.0 * kDegToRad;
  s.links[1].initial.longitudinal_equilibrium = true;
  for (int k : {0, 2}) {
    s.links[k].rigid.drag_cd = 2.2;
    s.links[k].rigid.drag_area = 2.0;
  }
  s.links[1].tether.drag_cd = 2.2;
  s.links[1].tether.drag_diameter = 2e-3;
  s.orbit.semi_major_axis = kEarthRadius + 289e3;
  s.orbit.inclination = 51.6 * kDegToRad;
  s.environment.enabled = true;
  s.environment.epoch = "2026-06-21T06:00:00Z";
  s.environment.gravity = GravityModel::kZonal;
  s.environment.zonal_degree = 2;
  // Harris-Priester, and NRLMSISE-00 at F10.7 = 150 and Ap = 27 (its density a function of the
  // place and the time along the tether's nodes, T 86; at F10.7 = 200 the 2 mm tether's
  // middle goes slack within 310 s, measured, which this taut model stops at).
  for (const AtmosphereModel atmosphere :
       {AtmosphereModel::kHarrisPriester, AtmosphereModel::kNrlmsise00}) {
    s.environment.atmosphere.model = atmosphere;
    s.environment.atmosphere.f107 = s.environment.atmosphere.f107a = 150.0;
    s.environment.atmosphere.ap = 27.0;
    const Model model = compile(s);
    EXPECT_EQ(energyCheck(model), EnergyCheck::kEnergyBalance);
    // (5400 s: a whole number of output intervals, which Simpson pairs)
    testing::InvariantRecord rec;
    const testing::InvariantRecord::Balance b =
        testing::energyBalanceOfRun(model, 5400.0, 0.5, 1e-11, "drag", rec);
    EXPECT_LT(b.work, -100.0);  // drag takes energy out
    EXPECT_LT(b.residual, 1e-8 * std::abs(b.work));
    EXPECT_LT(rec.mass_change, 1e-14);
  }
}

}  // namespace
}  // namespace tethys
