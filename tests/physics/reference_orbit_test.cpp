// A free first link's reference orbit (docs/theory.md 11.6): the osculating Kepler orbit of a
// state reproduces it; re-basing the reference changes nothing physical; and months of free
// flight keep the energy and angular momentum, with a drift that grows linearly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/run_series.hpp"
#include "chain/passes.hpp"
#include "chain/workspace.hpp"
#include "integrate/rebase_reference.hpp"
#include "tethys/invariants.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

namespace fs = std::filesystem;

// fromState(r, v, t0).at(t0) is (r, v) again, and the orbit is Kepler's: the planar orbit of the
// same elements gives the same motion a day later (the two only differ in how the perifocal
// frame is built), and the energy and angular momentum stay those of (r, v).
TEST(ReferenceOrbit, OsculatingOrbitReproducesItsState) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double a = kEarthRadius + 300e3 + 3e6 * (u(rng) + 1.0);
    const double e = trial == 0 ? 0.0 : 0.3 * (u(rng) + 1.0) * (trial % 3 == 0 ? 1e-6 : 1.0);
    const double nu = kPi * u(rng);
    const KeplerOrbit planar(kEarthMu, a, e, nu);
    const double node = u(rng), inclination = 1.5 * u(rng), perigee = u(rng);
    const Mat3 R = rotZ(node) * rotX(inclination) * rotZ(perigee);  // an inclined plane
    const OrbitState s = planar.at(0.0);
    const double t0 = 1000.0 * u(rng);
    const KeplerOrbit o = KeplerOrbit::fromState(kEarthMu, R * s.r, R * s.v, t0);
    const OrbitState back = o.at(t0);
    EXPECT_LT((back.r - R * s.r).norm(), 4e-16 * a * 10) << trial;
    EXPECT_LT((back.v - R * s.v).norm(), 4e-15 * s.v.norm()) << trial;
    const OrbitState later = o.at(t0 + 86400.0), later_planar = planar.at(86400.0);
    EXPECT_LT((later.r - R * later_planar.r).norm(), 1e-6 * a) << trial;
    EXPECT_NEAR(o.semiMajorAxis(), a, 1e-12 * a) << trial;
  }
}

// A free BICEPS with J2, the atmosphere and a current, deviated 3 km and 2 m/s from its
// reference: re-basing puts the centre of mass on the new reference and leaves every body's
// position and velocity (to an ulp of the orbit's radius, 1e-9 m, and of its speed), the
// invariants (the deviations count from the original reference through the offsets) and the
// accelerations where they were.
TEST(ReferenceOrbit, RebasingMovesNothingPhysical) {
  SystemSpec s = testing::biceps(2000.0, 2, FirstLinkMode::kFree);
  s.orbit.inclination = 51.6 * kDegToRad;
  for (LinkSpec& l : s.links) l.initial.pitch = 15.0 * kDegToRad;
  testing::withEveryEnvironmentModel(s);
  const Model model = compile(s);
  VecX y = initialState(model);
  const LinkLayout& L = model.links[0].layout;
  Vec3::Map(L.root_position.of(y.data())) += Vec3(1200.0, -2500.0, 1100.0);
  Vec3::Map(L.root_velocity.of(y.data())) += Vec3(0.4, 1.5, -1.2);
  const double t = 777.0;
  Workspace ws(model);
  VecX ydot0(model.stateSize()), ydot1(model.stateSize());
  ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot0.data()));
  std::vector<Vec3> D0, Ddot0, vdot0;
  for (const detail::LinkCache& c : ws.data().links) {
    D0.push_back(c.D);
    Ddot0.push_back(c.Ddot);
    vdot0.push_back(c.vdot.head<3>() + Vec3::Zero());
  }
  const Invariants inv0 = computeInvariants(model, ws);
  const double deviation0 = detail::referenceDeviation(model, ws, t, y.data());
  rebaseReferenceOrbit(model, ws, t, y.data());
  const double deviation1 = detail::referenceDeviation(model, ws, t, y.data());
  ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot1.data()));
  const Invariants inv1 = computeInvariants(model, ws);
  std::printf("deviation %.3f m -> %.2e m\n", deviation0, deviation1);
  EXPECT_GT(deviation0, 1000.0);
  EXPECT_LT(deviation1, 1e-8);
  const double r = D0[0].norm(), v = Ddot0[0].norm();
  for (int k = 0; k < model.numLinks(); ++k) {
    const detail::LinkCache& c = ws.data().links[k];
    EXPECT_LT((c.D - D0[k]).norm(), 4e-16 * r) << k;
    EXPECT_LT((c.Ddot - Ddot0[k]).norm(), 4e-16 * v) << k;
    // (the accelerations of the root: m/s^2 of ~9, to rounding)
    EXPECT_LT((c.vdot.head<3>() - vdot0[k]).norm(), 1e-12 * vdot0[k].norm() + 1e-14) << k;
  }
  // Nothing but the Encke deviation's derivative moves.
  auto in = [](const StateSlice& s, int i) { return i >= s.start && i < s.end(); };
  for (int i = 0; i < model.npos + model.nvel; ++i)
    if (!in(L.root_position, i) && !in(L.root_velocity, i))
      EXPECT_NEAR(ydot1[i], ydot0[i], 1e-12 * std::abs(ydot0[i]) + 1e-15) << i;
  const double E_scale = std::abs(inv0.energy_relative);
  std::printf("energy deviation %.9g -> %.9g J, relative energy %.9g -> %.9g J\n",
              inv0.energy_deviation, inv1.energy_deviation, inv0.energy_relative,
              inv1.energy_relative);
  EXPECT_NEAR(inv1.energy_deviation, inv0.energy_deviation, 1e-9 * E_scale);
  EXPECT_NEAR(inv1.energy_relative, inv0.energy_relative, 1e-9 * E_scale);
  EXPECT_LT((inv1.angular_momentum_deviation - inv0.angular_momentum_deviation).norm(),
            1e-9 * inv0.angular_momentum_relative.norm());
  EXPECT_LT((inv1.r_cm - inv0.r_cm).norm(), 4e-16 * r);
}

// Free flight (the months of it, shortened: make validate runs 1000 orbits and plots the
// curve): Fig. 5's station-keeping system with a free first link and no damping, 100 orbits at
// the default tolerance. With the reference re-based (1 m) the energy and angular momentum stay
// within 1e-6 of the relative-motion quantities, and their largest change so far grows no faster
// than linearly: its log-log slope over the run, fitted from orbit 10 on, at most 1.3 (1: linear,
// a random walk 0.5). Without re-basing the Encke deviation grows (1.3 km in 100 orbits), the
// error control follows it (rtol of a growing deviation) and the error grows as t^2.
TEST(ReferenceOrbit, FreeFlightDriftGrowsLinearly) {
  const fs::path file =
      fs::path(TETHYS_SOURCE_DIR) / "scenarios" / "stss-3body-stationkeeping.yaml";
  struct Drift {
    double energy = 0.0, angmom = 0.0, slope = 0.0;
    long rebases = 0;
  };
  auto run = [&](const std::string& rebase) {
    const LoadedScenario sc = loadScenario(
        file.string(),
        {"orbit.first_link=free", "links.tether.tether.damping=0", "simulation.duration_orbits=100",
         "simulation.output_interval_s=300", "simulation.rebase_distance_m=" + rebase});
    const Model model = compileScenario(sc);
    Workspace ws(model);
    std::vector<double> t, worst;
    double E0 = 0.0, scale_E = 0.0, scale_H = 0.0;
    Vec3 H0 = Vec3::Zero();
    Drift d;
    SimulationCallbacks cb;
    cb.output = [&](double time, const double* y) {
      std::vector<double> ydot(model.stateSize());
      evaluateDerivative(model, ws, time, y, ydot.data());
      const Invariants inv = computeInvariants(model, ws);
      if (t.empty()) {
        E0 = inv.energy_deviation;
        H0 = inv.angular_momentum_deviation;
        scale_E = inv.kinetic_relative + std::abs(inv.energy_relative - inv.kinetic_relative);
        scale_H = inv.angular_momentum_relative.norm();
      }
      d.energy = std::max(d.energy, std::abs(inv.energy_deviation - E0) / scale_E);
      d.angmom = std::max(d.angmom, (inv.angular_momentum_deviation - H0).norm() / scale_H);
      t.push_back(time);
      worst.push_back(d.energy);
      return true;
    };
    const SimulationResult r = simulate(model, sc.spec.simulation, initialState(model), cb);
    EXPECT_TRUE(r.ok) << r.error;
    d.rebases = r.rebases;
    // Least-squares slope of log(largest change so far) against log t, from orbit 10 on.
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < 10.0 * model.orbit.period() || !(worst[i] > 0.0)) continue;
      const double x = std::log(t[i]), y = std::log(worst[i]);
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    d.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return d;
  };
  const Drift on = run("1"), off = run("0");
  std::printf(
      "re-based (%ld times): energy %.2e, angular momentum %.2e, slope %.2f; not "
      "re-based: %.2e, %.2e, slope %.2f\n",
      on.rebases, on.energy, on.angmom, on.slope, off.energy, off.angmom, off.slope);
  EXPECT_LT(on.energy, 1e-6);
  EXPECT_LT(on.angmom, 1e-6);
  EXPECT_LT(on.slope, 1.3);
  EXPECT_GT(on.rebases, 10);
  EXPECT_EQ(off.rebases, 0);
  EXPECT_GT(off.slope, 1.5);  // the t^2 growth the re-basing removes
}

}  // namespace
}  // namespace tethys
