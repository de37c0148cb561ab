// Relative equilibria in the local orbital frame (docs/theory.md 12.4) against closed forms: a
// rigid body's principal alignments and their stability, the light tether pendulum's four
// in-plane equilibria, and Fig. 5's station: a run started at a stable equilibrium stays, one
// started beside an unstable one leaves it at the linearization's growth rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <random>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/run_series.hpp"
#include "analysis/relative_motion.hpp"
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"
#include "tethys/modes.hpp"
#include "tethys/orbit.hpp"
#include "tethys/scenario.hpp"

namespace tethys {
namespace {

namespace fs = std::filesystem;

double valueOf(const std::vector<std::pair<std::string, double>>& config, const std::string& n) {
  for (const auto& [name, v] : config)
    if (name == n) return v;
  ADD_FAILURE() << "no coordinate " << n;
  return NAN;
}

std::vector<VecX> startsFor(const Model& model, int count) {
  const VecX y0 = initialState(model);
  std::vector<VecX> starts = {y0};
  for (VecX& s : randomStarts(model, 0.0, y0, count, 7)) starts.push_back(std::move(s));
  return starts;
}

// A pinned body with Fig. 5's station inertia (products included). Torque-free in L requires
// the orbit normal (the body turns about it at n: omega x I omega = 0) and the local vertical
// (the gravity-gradient torque 3 n^2 rhat x I rhat = 0) to be principal axes: the 24
// rotations that put the principal axes on L's axes. Each is stable exactly where the
// linearized Euler equations say (theory.md 12.3, in L's axes x radial, y track, z normal):
// pitch Iy > Ix, and the roll-yaw quartic a s^4 + b s^2 + c with a, b, c > 0, b^2 > 4 a c;
// where not, it grows at the rate those equations give, to 1e-9 (measured 3e-11).
TEST(Equilibrium, RigidBodyEquilibriaAreThePrincipalAlignments) {
  SystemSpec s = testing::loneBody(289e3);
  s.orbit.first_link = FirstLinkMode::kPinned;
  s.links[0].rigid.inertia_cm << 1091430, -8135, 328108, -8135, 8646050, 27116, 328108, 27116,
      8286760;
  const Model model = compile(s);
  const Mat3 I = s.links[0].rigid.inertia_cm;
  const EquilibriumSearch found = findEquilibria(model, 0.0, startsFor(model, 400));
  EXPECT_EQ(found.distinct.size(), 24u);
  int stable = 0;
  double worst_growth = 0.0;
  for (const DistinctEquilibrium& d : found.distinct) {
    const auto config = configurationInOrbitalFrame(model, 0.0, d.equilibrium.y);
    const Mat3 R = rotation321(valueOf(config, "body.pitch"), valueOf(config, "body.roll"),
                               valueOf(config, "body.yaw"));  // body axes in L
    const Mat3 IL = R * I * R.transpose();
    const double off = std::max({std::abs(IL(0, 1)), std::abs(IL(0, 2)), std::abs(IL(1, 2))});
    EXPECT_LT(off / IL.norm(), 1e-9) << "not a principal alignment";
    EXPECT_EQ(d.equilibrium.neutral_directions, 0);
    const double Ix = IL(0, 0), Iy = IL(1, 1), Iz = IL(2, 2);
    const double a = Ix * Iy, b = 4 * Ix * (Iz - Ix) + Iy * (Iz - Iy) + std::pow(Ix + Iy - Iz, 2),
                 c = 4 * (Iz - Iy) * (Iz - Ix);
    const bool closed_form_stable = Iy > Ix && b > 0 && c > 0 && b * b > 4 * a * c;
    EXPECT_EQ(d.unstable_modes == 0, closed_form_stable)
        << "Ix, Iy, Iz = " << Ix << ", " << Iy << ", " << Iz;
    // The growth rate: pitch lambda^2 = 3 n^2 (Ix - Iy) / Iz; roll-yaw s^2 = lambda^2 / n^2 the
    // roots of a s^4 + b s^2 + c, growing at max Re sqrt(s^2).
    const double n = model.orbit.meanMotion();
    double growth = Iy < Ix ? n * std::sqrt(3.0 * (Ix - Iy) / Iz) : 0.0;
    const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4 * a * c));
    for (const std::complex<double> s2 : {(-b + disc) / (2 * a), (-b - disc) / (2 * a)})
      growth = std::max(growth, n * std::abs(std::sqrt(s2).real()));
    if (!closed_form_stable) {
      EXPECT_NEAR(d.max_growth_rate / growth, 1.0, 1e-9)
          << "Ix, Iy, Iz = " << Ix << ", " << Iy << ", " << Iz;
      worst_growth = std::max(worst_growth, std::abs(d.max_growth_rate / growth - 1.0));
    }
    stable += closed_form_stable;
  }
  // (this inertia: the largest moment along the normal and the smallest along the vertical,
  // with the axes' four signs)
  EXPECT_EQ(stable, 4);
  std::printf("growth rates of the 20 unstable alignments: within %.1e of the closed forms\n",
              worst_growth);
}

// `initial: {principal_axes: true}` starts the same body, free, with its centre of mass off its
// frame's origin, at the stable alignment: in L its
// inertia is diagonal (to the eigen-solver's rounding) with ascending moments along x, y, z, it
// is already an equilibrium, and none of its modes grows; refused on a tether. Newton moves the
// attitude by 4e-8 rad: gravity is expanded to second order about the frame's origin (T 9),
// 0.37 m from the centre of mass, which differs from the expansion about it by O(|c| / r) =
// 5.6e-8 of the gravity-gradient torque; the bound is 1e-7.
TEST(Equilibrium, PrincipalAxesStartIsTheStableAlignment) {
  SystemSpec s = testing::loneBody(289e3);  // (free: it turns about its centre of mass)
  s.links[0].rigid.inertia_cm << 1091430, -8135, 328108, -8135, 8646050, 27116, 328108, 27116,
      8286760;
  s.links[0].rigid.center_of_mass = Vec3(0.3, -0.2, 0.1);  // (principal about the centre of mass)
  s.links[0].initial = LinkInitial();
  s.links[0].initial.principal_axes = true;
  const Model model = compile(s);
  const VecX y = initialState(model);
  const auto config = configurationInOrbitalFrame(model, 0.0, y);
  const Mat3 R = rotation321(valueOf(config, "body.pitch"), valueOf(config, "body.roll"),
                             valueOf(config, "body.yaw"));
  const Mat3 IL = R * s.links[0].rigid.inertia_cm * R.transpose();
  EXPECT_LT(std::max({std::abs(IL(0, 1)), std::abs(IL(0, 2)), std::abs(IL(1, 2))}) / IL.norm(),
            1e-12);
  EXPECT_LT(IL(0, 0), IL(1, 1));
  EXPECT_LT(IL(1, 1), IL(2, 2));
  const Equilibrium e = findEquilibrium(model, 0.0, y);
  EXPECT_TRUE(e.converged);
  const auto solved = configurationInOrbitalFrame(model, 0.0, e.y);
  for (const char* c : {"body.pitch", "body.roll", "body.yaw"})  // (already one)
    EXPECT_NEAR(valueOf(solved, c), valueOf(config, c), 1e-7) << c;
  for (const Mode& m : naturalModes(linearize(model, 0.0, y)))
    EXPECT_FALSE(isGrowing(m, model.orbit.meanMotion()));
  SystemSpec bad = testing::lightTetherPendulum(1000.0);
  bad.links[1].initial.principal_axes = true;
  EXPECT_THROW(compile(bad), SpecError);
}

// The light pendulum of modes_test: in the orbiting frame the tip moves on a sphere of radius l
// about the orbit point r0 in the potential U = -mu / rho - n^2 rho^2 / 2 (in plane, rho the
// tip's distance from the Earth's centre, rho^2 = r0^2 + l^2 + 2 r0 l cos(theta)). dU/dtheta =
// (mu / rho^2 - n^2 rho) drho/dtheta vanishes at theta = 0, 180 deg and where rho = r0:
// cos(theta) = -l / (2 r0), just beyond +-90 deg. There U'' = -3 n^2 l^2 sin^2(theta), so the
// in-plane motion grows at sqrt(3) n sin(theta) (the Coriolis force is along the tether).
TEST(Equilibrium, TetherPendulumHasItsFourInPlaneEquilibria) {
  const double l = 1000.0;
  const Model model = compile(testing::lightTetherPendulum(l));
  const double n = model.orbit.meanMotion(), r0 = model.orbit.semiMajorAxis();
  const double beyond = std::acos(-l / (2.0 * r0));  // [rad] 90.0042 deg
  const EquilibriumSearch found = findEquilibria(model, 0.0, startsFor(model, 60));
  struct Expected {
    double pitch;
    bool stable;
    bool seen = false;
  };
  Expected expected[4] = {{0.0, true}, {kPi, true}, {beyond, false}, {-beyond, false}};
  for (const DistinctEquilibrium& d : found.distinct) {
    const auto config = configurationInOrbitalFrame(model, 0.0, d.equilibrium.y);
    const double pitch = valueOf(config, "tether.pitch"), roll = valueOf(config, "tether.roll");
    EXPECT_EQ(d.equilibrium.neutral_directions, 6);  // (both spheres' attitudes)
    if (std::abs(roll) > 1e-6) continue;             // (out of the plane: near roll +-90 deg)
    bool matched = false;
    for (Expected& e : expected)
      if (std::abs(std::remainder(pitch - e.pitch, 2 * kPi)) < 1e-8) {
        matched = e.seen = true;
        EXPECT_EQ(d.unstable_modes == 0, e.stable) << "pitch " << pitch / kDegToRad;
        if (!e.stable)
          EXPECT_NEAR(d.max_growth_rate / (std::sqrt(3.0) * n * std::sin(beyond)), 1.0, 1e-6);
      }
    EXPECT_TRUE(matched) << "an in-plane equilibrium at pitch " << pitch / kDegToRad << " deg";
  }
  for (const Expected& e : expected) EXPECT_TRUE(e.seen) << e.pitch / kDegToRad;
}

// A random 5-link chain (bodies with products of inertia and centres of mass 2 m off their
// joints, tethers of 50-500 m with 2 modes per direction) from everything along the local
// vertical and unstretched: its stiffnesses span 1e9 (a short tether's second longitudinal mode
// against an attitude), and only the longitudinal phase first (T 54) lets Newton converge.
TEST(Equilibrium, StiffRandomChainConverges) {
  std::mt19937 rng(11);
  SystemSpec s = testing::constantChain(rng, 5, 2);
  s.orbit.first_link = FirstLinkMode::kPinned;
  s.orbit.eccentricity = 0.0;  // (on an elliptic orbit nothing is at rest in L)
  for (LinkSpec& l : s.links) l.initial = LinkInitial();
  const Model model = compile(s);
  const Equilibrium e = findEquilibrium(model, 0.0, initialState(model));
  std::printf("%d iterations, residual %.2e (%s)\n", e.iterations, e.residual, e.worst.c_str());
  EXPECT_TRUE(e.converged) << e.message;
  const Linearization lin = linearize(model, 0.0, e.y);
  const double n = model.orbit.meanMotion();
  for (int i = lin.nq; i < 2 * lin.nq; ++i)  // (accelerations relative to L: per rad or m)
    EXPECT_LT(std::abs(lin.rates[i]), 1e-6 * n * n) << lin.names[i];
}

fs::path fig5File() {
  return fs::path(TETHYS_SOURCE_DIR) / "scenarios" / "stss-3body-stationkeeping.yaml";
}

// Fig. 5's station (the paper: "a new platform equilibrium"): `initial: equilibrium` from
// start angles near the stable equilibrium that `tethys equilibria` lists first with the tether
// up (station pitch 43.36, roll 3.12, yaw 131.58 deg): no growing mode, and a run of one orbit
// started there stays there (the integrator's error excites the subsatellite's stiff pitch,
// measured 1.4e-4 deg, and moves the station by 1e-10 deg).
TEST(Equilibrium, Fig5StableEquilibriumHoldsInARun) {
  const LoadedScenario sc = loadScenario(
      fig5File().string(), {"initial=equilibrium", "links.station.initial.pitch_deg=45",
                            "links.station.initial.roll_deg=3", "links.station.initial.yaw_deg=130",
                            "simulation.duration_orbits=1", "simulation.output_interval_s=60"});
  const Model model = compileScenario(sc);
  const VecX y0 = scenarioInitialState(sc, model);
  const double n = model.orbit.meanMotion();
  for (const Mode& m : naturalModes(linearize(model, 0.0, y0))) EXPECT_FALSE(isGrowing(m, n));
  const auto config = configurationInOrbitalFrame(model, 0.0, y0);
  EXPECT_NEAR(valueOf(config, "station.pitch") / kDegToRad, 43.36, 0.01);
  const testing::Series run = testing::runSeries(model, y0, sc.spec.simulation);
  for (const char* c : {"station.pitch_deg", "station.roll_deg", "station.yaw_deg",
                        "tether.pitch_deg", "tether.roll_deg", "subsatellite.pitch_deg"}) {
    const std::vector<double>& v = run[c];
    double worst = 0.0;
    for (double x : v) worst = std::max(worst, std::abs(x - v.front()));
    std::printf("%s: %.9f deg, largest change over an orbit %.2e deg\n", c, v.front(), worst);
    EXPECT_LT(worst, std::string(c).rfind("subsatellite", 0) == 0 ? 1e-3 : 1e-7) << c;
  }
}

// The critical points of a pinned body's effective potential in L (x radial, z normal), its
// attitude R (body -> L) turning at n about z and a constant force F = f x pulling at the body
// point d (its centre of mass at the origin):
//   U(R) = 3 n^2 / 2 x^T R I R^T x - n^2 / 2 z^T R I R^T z - f x^T R d
// (the gravity gradient, the rotation's centrifugal term, the force's work): an independent
// formulation of the body's relative equilibria. Newton's iteration on the gradient (central
// differences in a body rotation R exp([e])) from 400 attitudes uniform on SO(3); distinct when
// their rotations differ by more than 1e-4.
std::vector<Mat3> effectivePotentialEquilibria(const Mat3& I, const Vec3& d, double f, double n) {
  const Vec3 x = Vec3::UnitX(), z = Vec3::UnitZ();
  const auto U = [&](const Mat3& R) {
    const Mat3 IL = R * I * R.transpose();
    return 1.5 * n * n * x.dot(IL * x) - 0.5 * n * n * z.dot(IL * z) - f * x.dot(R * d);
  };
  const auto turn = [](const Vec3& e) {
    const double a = e.norm();
    return a > 0.0 ? Mat3(Eigen::AngleAxisd(a, e / a)) : Mat3::Identity();
  };
  const auto gradient = [&](const Mat3& R) {
    Vec3 g;
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = 1e-6 * Vec3::Unit(i);
      g[i] = (U(turn(e) * R) - U(turn(-e) * R)) / 2e-6;
    }
    return g;
  };
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  std::vector<Mat3> found;
  for (int s = 0; s < 400; ++s) {
    Mat3 R = testing::drawQuat([&] { return normal(rng); }).toRotationMatrix();
    bool converged = false;
    for (int it = 0; it < 60 && !converged; ++it) {
      Mat3 H;
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = 1e-4 * Vec3::Unit(i);
        H.col(i) = (gradient(turn(e) * R) - gradient(turn(-e) * R)) / 2e-4;
      }
      Vec3 step = -(0.5 * (H + H.transpose())).completeOrthogonalDecomposition().solve(gradient(R));
      if (step.norm() > 0.3) step *= 0.3 / step.norm();
      R = turn(step) * R;
      converged = step.norm() < 1e-10;
    }
    if (!converged || gradient(R).norm() > 1e-6 * n * n * I.trace()) continue;
    bool known = false;
    for (const Mat3& F : found) known = known || (F - R).norm() < 1e-4;
    if (!known) found.push_back(R);
  }
  return found;
}

// Fig. 5's system has 32 taut relative equilibria, and recombining the links' configurations
// finds all of them (T 55a; 200 random starts alone found 24): the tether along the local
// vertical, up or down, the subsatellite along it, outboard or inboard (its centre of mass
// beyond its attachment or short of it), and the station at each of the 8 critical points of
// its effective potential under the tether's 44 N pull at its (1, 1, 1) m offset, up or down
// (8 x 2 x 2; a different set of 8 for each direction). tethys's stations are within 0.16 deg
// of them (measured): the pull varies by a few tenths of a newton with the configuration (the
// tidal load along the tether). The other equilibria found have a compressed tether.
TEST(Equilibrium, Fig5HasThirtyTwoTautEquilibria) {
  const LoadedScenario sc = loadScenario(fig5File().string());
  const Model model = compileScenario(sc);
  const double n = model.orbit.meanMotion();
  std::vector<VecX> starts = {scenarioInitialState(sc, model)};
  for (VecX& s : randomStarts(model, 0.0, starts[0], 200, 1)) starts.push_back(std::move(s));
  EquilibriumOptions no_recombination;
  no_recombination.recombine = false;
  const int random_only = findEquilibria(model, 0.0, starts, no_recombination).taut();
  const EquilibriumSearch search = findEquilibria(model, 0.0, starts);
  std::printf("taut equilibria: %d from the random starts, %d with %d recombined starts (of %zu)\n",
              random_only, search.taut(), search.recombined_starts, search.distinct.size());
  EXPECT_LT(random_only, 32);
  ASSERT_EQ(search.taut(), 32);
  const Mat3 I = sc.spec.system.links[0].rigid.inertia_cm;
  int matched[2][2] = {{0, 0}, {0, 0}};  // [tether up][subsatellite outboard]
  std::vector<Mat3> stations[2] = {effectivePotentialEquilibria(I, Vec3(1, 1, 1), -44.0, n),
                                   effectivePotentialEquilibria(I, Vec3(1, 1, 1), 44.0, n)};
  EXPECT_EQ(stations[0].size(), 8u);
  EXPECT_EQ(stations[1].size(), 8u);
  std::vector<int> seen[2][2];
  for (const DistinctEquilibrium& d : search.distinct) {
    if (!d.taut) continue;
    const auto c = configurationInOrbitalFrame(model, 0.0, d.equilibrium.y);
    const double pitch = valueOf(c, "tether.pitch");
    // On the local vertical, to the tilt of the offsets (4e-6 rad measured).
    EXPECT_LT(std::abs(valueOf(c, "tether.roll")), 1e-5);
    EXPECT_LT(std::abs(std::sin(pitch)), 1e-5);
    const int up = std::cos(pitch) > 0.0 ? 1 : 0;
    const double sub_pitch = valueOf(c, "subsatellite.pitch");
    EXPECT_LT(std::abs(std::sin(sub_pitch - pitch)), 1e-5);
    const int outboard = std::cos(sub_pitch - pitch) > 0.0 ? 1 : 0;
    const Mat3 R = rotation321(valueOf(c, "station.pitch"), valueOf(c, "station.roll"),
                               valueOf(c, "station.yaw"));
    int which = -1;
    for (size_t i = 0; i < stations[up].size(); ++i)
      if (Eigen::AngleAxisd(R.transpose() * stations[up][i]).angle() < 0.5 * kDegToRad)
        which = static_cast<int>(i);
    EXPECT_GE(which, 0) << "the station is at no critical point of its effective potential";
    EXPECT_EQ(std::count(seen[up][outboard].begin(), seen[up][outboard].end(), which), 0);
    seen[up][outboard].push_back(which);
    ++matched[up][outboard];
  }
  for (int up = 0; up < 2; ++up)
    for (int out = 0; out < 2; ++out) EXPECT_EQ(matched[up][out], 8) << up << out;
}

// Fig. 5's system with a free first link: its place along track is held (the circular orbit's
// neutral direction, T 54), and at rest in L the whole system must turn at the reference rate n:
// the centre of mass sits above the reference radius a by I_d / (m a), I_d = sum m_i d_i^2 the
// radial moment of the masses about it (from sum m_i n^2 r_i = sum mu m_i / r_i^2 to first
// order in d / a: 0.33 m here), matched to 1 % (the closed form's dumbbell along the vertical
// ignores the 1 m offsets and the bodies' sizes).
TEST(Equilibrium, FreeChainCentreOfMassSitsAboveTheOrbit) {
  const LoadedScenario sc =
      loadScenario(fig5File().string(), {"orbit.first_link=free", "initial=equilibrium"});
  const Model model = compileScenario(sc);
  const VecX y = scenarioInitialState(sc, model);
  Workspace ws(model);
  computePositions(model, ws, 0.0, y.data());
  computeVelocities(model, ws, y.data());
  const Invariants inv = computeInvariants(model, ws);
  const OrbitState o = model.orbit.at(0.0);
  const Vec3 radial = o.r.normalized();
  const double above = radial.dot(inv.r_cm) - o.r.norm();  // [m]
  // The dumbbell along the vertical: station M at 0, tether rho over [0, l], tip m at l + stretch.
  const auto config = configurationInOrbitalFrame(model, 0.0, y);
  const double M = 90000.0, m = 500.0, rho = 0.0049, l = 20000.0;
  const double tip = l + valueOf(config, "tether.long1") + 0.5;  // (+ the tip's lever)
  const double total = M + m + rho * l;
  const double x_cm = (rho * l * l / 2.0 + m * tip) / total;
  const double I_d = M * x_cm * x_cm + rho * (std::pow(l - x_cm, 3) + std::pow(x_cm, 3)) / 3.0 +
                     m * (tip - x_cm) * (tip - x_cm);
  const double expected = I_d / (total * o.r.norm());
  std::printf(
      "centre of mass %.4f m above the reference orbit (closed form %.4f m); along track "
      "held at %.3f m\n",
      above, expected, valueOf(config, "station.hill_y"));
  EXPECT_NEAR(above / expected, 1.0, 0.01);
  // Every acceleration relative to L at the rounding floor in the coordinate's own size, along
  // track too, which is held and not solved for: converged by the step criterion (T 54) the
  // residual is that floor, measured 2.2e-9 n^2 s_i here (1.3e-8 on the stiff random chain);
  // the bound is 1e-8 n^2 s_i.
  const Linearization lin = linearize(model, 0.0, y);
  const double n = model.orbit.meanMotion();
  const detail::RelativeLayout rl = detail::relativeLayout(model, y, n);
  for (int i = 0; i < lin.nq; ++i)
    EXPECT_LT(std::abs(lin.rates[lin.nq + i]), 1e-8 * n * n * rl.scale[i]) << lin.names[i];
}

// The linearization's frequencies against tethys's own nonlinear runs: Fig. 5's system without
// damping at its stable equilibrium, started in one mode (the real part of its eigenvector,
// amplitude 1e-4 of its largest entry, so that no other mode is excited), oscillates at that
// mode's frequency: the period of its main coordinate over about 10 cycles (upward crossings,
// interpolated) within 1e-4 for the tether's pitch libration (1.726 n), its in-plane string
// mode (12.9 n) and its longitudinal mode (65.6 n).
TEST(Equilibrium, LinearizedFrequenciesMatchTheNonlinearRun) {
  const LoadedScenario sc = loadScenario(
      fig5File().string(), {"initial=equilibrium", "links.station.initial.pitch_deg=45",
                            "links.station.initial.roll_deg=3", "links.station.initial.yaw_deg=130",
                            "links.tether.tether.damping=0"});
  const Model model = compileScenario(sc);
  const VecX y_eq = scenarioInitialState(sc, model);
  const double n = model.orbit.meanMotion();
  const Linearization lin = linearize(model, 0.0, y_eq);
  const std::vector<Mode> modes = naturalModes(lin);
  Workspace ws(model);
  computePositions(model, ws, 0.0, y_eq.data());
  const detail::OrbitalFrame F = detail::orbitalFrameAt(ws.data().orbit_state);
  const detail::RelativeLayout rl = detail::relativeLayout(model, y_eq, n);
  struct Case {
    const char* coordinate;  // the mode's main coordinate (Linearization::participantName)
    const char* column;      // its output column
  };
  for (const Case& c :
       {Case{"tether.pitch", "tether.pitch_deg"}, Case{"tether.inplane1", "tether.inplane1_m"},
        Case{"tether.long1", "tether.long1_m"}}) {
    const Mode* mode = nullptr;
    for (const Mode& m : modes)
      if (m.frequency > 0.0 && lin.participantName(m.dominant) == c.coordinate) mode = &m;
    ASSERT_NE(mode, nullptr) << c.coordinate;
    const VecX z = 1e-4 * mode->shape.real();
    const VecX y0 = detail::stateAt(model, rl, F, y_eq, z);
    SimulationSpec sim = sc.spec.simulation;
    const double period = 2.0 * kPi / mode->frequency;
    sim.duration = 10.5 * period;
    sim.output_interval = period / 200.0;
    const testing::Series run = testing::runSeries(model, y0, sim);
    const double measured = testing::meanPeriod(run["time_s"], run[c.column]);
    std::printf("%s: linearized %.6f n (period %.3f s), nonlinear run %.3f s (ratio %.2e)\n",
                c.coordinate, mode->frequency / n, period, measured, measured / period - 1.0);
    EXPECT_NEAR(measured / period, 1.0, 1e-4) << c.coordinate;
  }
}

// Beside the unstable equilibrium that the scenario's own start converges to (station pitch
// -4.30, roll 39.57, yaw 38.94 deg; one real eigenvalue pair +-0.788 n), a 1e-7 rad nudge grows
// in the nonlinear run at the linearization's rate: the slope of log|deviation| between 6 and 10
// e-folds (the neutral oscillations the nudge also starts are then below e^-6 of it, and the
// deviation, 2e-3 rad at most, is still small) matches Re lambda within 1 %.
TEST(Equilibrium, Fig5UnstableEquilibriumIsLeftAtItsGrowthRate) {
  const LoadedScenario sc = loadScenario(
      fig5File().string(),
      {"initial=equilibrium", "simulation.duration_orbits=2.2", "simulation.output_interval_s=20"});
  const Model model = compileScenario(sc);
  VecX y0 = scenarioInitialState(sc, model);
  double growth = 0.0;
  int growing = 0;
  for (const Mode& m : naturalModes(linearize(model, 0.0, y0)))
    if (isGrowing(m, model.orbit.meanMotion())) growth = std::max(growth, m.growth_rate), ++growing;
  ASSERT_EQ(growing, 1);
  EXPECT_NEAR(growth / model.orbit.meanMotion(), 0.788, 0.001);
  const VecX y_eq = y0;
  const double* q = model.links[0].layout.attitude.of(y0.data());
  const Quat nudged = Quat(q[0], q[1], q[2], q[3]) * Quat(Eigen::AngleAxisd(1e-7, Vec3::UnitY()));
  double* qy = model.links[0].layout.attitude.of(y0.data());
  qy[0] = nudged.w(), qy[1] = nudged.x(), qy[2] = nudged.y(), qy[3] = nudged.z();
  const testing::Series run = testing::runSeries(model, y0, sc.spec.simulation);
  const std::vector<double>& t = run["time_s"];
  std::vector<double> dev;  // the station's angles' distance from the equilibrium [deg]
  for (size_t i = 0; i < t.size(); ++i)
    dev.push_back(std::hypot(run["station.pitch_deg"][i] - run["station.pitch_deg"][0],
                             run["station.roll_deg"][i] - run["station.roll_deg"][0],
                             run["station.yaw_deg"][i] - run["station.yaw_deg"][0]));
  // Least-squares slope of log(dev) over t in [4, 8] / growth.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 6.0 / growth && t[i] <= 10.0 / growth && dev[i] > 0) {
      const double x = t[i], yv = std::log(dev[i]);
      sx += x, sy += yv, sxx += x * x, sxy += x * yv, ++m;
    }
  ASSERT_GT(m, 10);
  const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  std::printf("growth: linearization %.6e 1/s, nonlinear run %.6e 1/s (ratio %.5f)\n", growth,
              slope, slope / growth);
  EXPECT_NEAR(slope / growth, 1.0, 0.01);
}

// A start that does not converge says so, with its residual, and a scenario that asks for an
// equilibrium it cannot reach is refused at the key that asked.
TEST(Equilibrium, NonConvergingStartsSaySo) {
  const Model model = compile(testing::lightTetherPendulum(1000.0));
  const VecX y0 = initialState(model);
  EquilibriumOptions few;
  few.max_iterations = 1;
  VecX start = y0;
  start[model.links[1].layout.attitude.start] = 1.0;  // pitch 57 deg: more than one step away
  const Equilibrium e = findEquilibrium(model, 0.0, start, few);
  EXPECT_FALSE(e.converged);
  EXPECT_GT(e.residual, few.tolerance);
  EXPECT_EQ(e.worst, "tether.pitch_rate");
  EXPECT_NE(e.message.find("no convergence in 1 iterations"), std::string::npos) << e.message;
  EXPECT_THROW(findEquilibrium(model, 0.0, y0.head(3)), std::invalid_argument);
  EquilibriumOptions bad;
  bad.solve_links = {true};
  EXPECT_THROW(findEquilibrium(model, 0.0, y0, bad), std::invalid_argument);
  bad.solve_links.clear();
  bad.tolerance = NAN;
  EXPECT_THROW(findEquilibrium(model, 0.0, y0, bad), std::invalid_argument);
  // The tether along the orbit normal (roll 90 deg): its pitch is not defined there, and the
  // scenario is refused with the residual at links.tether.initial.
  try {
    const LoadedScenario sc =
        loadScenario(fig5File().string(),
                     {"links.tether.initial.equilibrium=true", "links.tether.initial.roll_deg=90",
                      "links.tether.initial.pitch_deg=0"});
    const Model m = compileScenario(sc);
    const VecX y = scenarioInitialState(sc, m);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& err) {
    const std::string what = err.what();
    std::printf("refused: %s\n", what.c_str());
    EXPECT_NE(what.find("stss-3body-stationkeeping.yaml:"), std::string::npos) << what;
    EXPECT_NE(what.find("no relative equilibrium"), std::string::npos) << what;
    EXPECT_NE(what.find("residual"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tethys
