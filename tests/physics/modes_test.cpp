// Linearization in the local orbital frame and the natural modes (docs/theory.md 12) against
// closed forms: a rigid body's gravity-gradient libration, and the pendulum of a light tether
// with its l / r correction.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <random>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/spectra.hpp"
#include "analysis/relative_motion.hpp"
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/modes.hpp"
#include "tethys/scenario.hpp"

namespace tethys {
namespace {

// The mode in which coordinate `name` takes part most, among the oscillating ones.
const Mode& modeOf(const Linearization& lin, const std::vector<Mode>& modes,
                   const std::string& name) {
  int c = -1;
  for (int i = 0; i < lin.nq; ++i)
    if (lin.names[i] == name) c = i;
  EXPECT_GE(c, 0) << name;
  const Mode* best = nullptr;
  for (const Mode& m : modes)
    if (m.frequency > 0.0 && (!best || m.participation[c] > best->participation[c])) best = &m;
  EXPECT_NE(best, nullptr);
  return *best;
}

// A 1000 kg body at 400 km, principal moments (100, 200, 250) kg m^2 along L (x radial, y along
// track, z normal), its first link pinned to the circular orbit or free.
constexpr double kIx = 100.0, kIy = 200.0, kIz = 250.0;
SystemSpec principalBody(FirstLinkMode mode) {
  SystemSpec s = testing::loneBody(400e3);
  s.orbit.first_link = mode;
  s.links[0].rigid.inertia_cm = Vec3(kIx, kIy, kIz).asDiagonal();
  s.links[0].initial.pitch = 0.0;
  return s;
}

// A rigid body pinned to a circular orbit, principal axes along L (x radial, y along track,
// z normal). Linearized Euler equations with the gravity-gradient torque 3 n^2 rhat x I rhat
// (theory.md 12.3): pitch w^2 = 3 n^2 (Iy - Ix) / Iz; roll and yaw (about y and x) couple,
// Ix Iy s^4 + [4 Ix (Iz - Ix) + Iy (Iz - Iy) + (Ix + Iy - Iz)^2] s^2 + 4 (Iz - Iy)(Iz - Ix) = 0
// with s = lambda / n (Hughes, "Spacecraft Attitude Dynamics", 9.3, in these axes).
TEST(Modes, RigidBodyLibrationMatchesTheClosedForms) {
  const double Ix = kIx, Iy = kIy, Iz = kIz;
  const Model model = compile(principalBody(FirstLinkMode::kPinned));
  const double n = model.orbit.meanMotion();
  const Linearization lin = linearize(model, 0.0, initialState(model));
  ASSERT_EQ(lin.nq, 3);
  const std::vector<Mode> modes = naturalModes(lin);
  ASSERT_EQ(modes.size(), 3u);
  const double pitch = n * std::sqrt(3.0 * (Iy - Ix) / Iz);
  const double a = Ix * Iy, b = 4 * Ix * (Iz - Ix) + Iy * (Iz - Iy) + std::pow(Ix + Iy - Iz, 2),
               c = 4 * (Iz - Iy) * (Iz - Ix);
  const double root = std::sqrt(b * b - 4 * a * c);
  const double slow = n * std::sqrt((b - root) / (2 * a)),
               fast = n * std::sqrt((b + root) / (2 * a));
  const double expected[3] = {slow, pitch, fast};  // (0.690 n, 1.095 n, 1.774 n)
  for (int i = 0; i < 3; ++i) {
    std::printf("mode %d: %.10f n (closed form %.10f n), Re/|lambda| %.1e, %s\n", i,
                modes[i].frequency / n, expected[i] / n,
                modes[i].eigenvalue.real() / std::abs(modes[i].eigenvalue),
                lin.names[modes[i].dominant].c_str());
    EXPECT_NEAR(modes[i].frequency / expected[i], 1.0, 1e-8);
    EXPECT_LT(std::abs(modes[i].eigenvalue.real()), 1e-8 * std::abs(modes[i].eigenvalue));
  }
  EXPECT_EQ(lin.names[modes[1].dominant], "body.rot_z");  // pitch is about the orbit normal
}

// The same body free: its centre of mass moves in Hill's frame (the root coordinates), where the
// Clohessy-Wiltshire equations give an in-plane and an out-of-plane oscillation at n, and a
// double zero (a drift along track; the attitude's closed forms are those above, the coupling
// through the body's second moments being of order (size / r)^2).
TEST(Modes, FreeBodyOrbitsInHillsFrameAtTheMeanMotion) {
  const Model model = compile(principalBody(FirstLinkMode::kFree));
  const double n = model.orbit.meanMotion();
  const Linearization lin = linearize(model, 0.0, initialState(model));
  ASSERT_EQ(lin.nq, 6);
  const std::vector<Mode> modes = naturalModes(lin);
  int at_n = 0;
  for (const Mode& m : modes) {
    std::printf("%.10f n, growth %.1e n, %s\n", m.frequency / n, m.growth_rate / n,
                lin.names[m.dominant].c_str());
    if (std::abs(m.frequency / n - 1.0) < 1e-8) {
      ++at_n;
      EXPECT_EQ(lin.names[m.dominant].rfind("body.hill_", 0), 0u);
    }
  }
  EXPECT_EQ(at_n, 2);  // the in-plane (x, y) and the out-of-plane (z) oscillations
  EXPECT_NEAR(modeOf(lin, modes, "body.rot_z").frequency / (n * std::sqrt(3.0 * (kIy - kIx) / kIz)),
              1.0, 1e-8);
}

// A 90 t spherical platform pinned to a circular orbit, a 1 km inextensible tether of
// negligible mass (1e-6 kg/m) and a 500 kg tip body, all joints at centres of mass. In the
// orbiting frame the tip moves on a sphere of radius l about the orbit point r0; the exact
// potential -mu/|R| - n^2 (R_x^2 + R_y^2)/2 gives (theory.md 12.3)
//   pitch: w_p^2 = n^2 (r0 / l) (1 - (r0 / (r0 + l))^3)   (3 n^2 (1 - 2 l / r0 + ...))
//   roll:  w_r^2 = n^2 + w_p^2                            (4 n^2 (...))
TEST(Modes, TetherPendulumMatchesTheExactPotential) {
  const Model model = compile(testing::lightTetherPendulum(1000.0));
  const double n = model.orbit.meanMotion(), r0 = model.orbit.semiMajorAxis(), l = 1000.0;
  const Linearization lin = linearize(model, 0.0, initialState(model));
  const std::vector<Mode> modes = naturalModes(lin);
  const double wp = n * std::sqrt(r0 / l * (1.0 - std::pow(r0 / (r0 + l), 3)));
  const double wr = std::sqrt(n * n + wp * wp);
  const Mode& pitch = modeOf(lin, modes, "tether.pitch");
  const Mode& roll = modeOf(lin, modes, "tether.roll");
  std::printf("pitch %.10f n (exact %.10f n, sqrt(3) = %.10f), roll %.10f n (exact %.10f n)\n",
              pitch.frequency / n, wp / n, std::sqrt(3.0), roll.frequency / n, wr / n);
  EXPECT_NEAR(pitch.frequency / wp, 1.0, 1e-7);
  EXPECT_NEAR(roll.frequency / wr, 1.0, 1e-7);
  EXPECT_GT(std::abs(pitch.frequency / (std::sqrt(3.0) * n) - 1.0), 1e-4);  // (l/r0 shows)
  EXPECT_GT(pitch.participation[pitch.dominant], 0.5);
  for (const Mode* m : {&pitch, &roll})
    EXPECT_LT(std::abs(m->eigenvalue.real()), 1e-8 * std::abs(m->eigenvalue));
}

// A conservative chain at a relative equilibrium: the linearized motion is Hamiltonian
// (gyroscopic in the rotating frame), so its spectrum is symmetric about the imaginary axis:
// -conj(lambda) is an eigenvalue with lambda. Measured against max(|lambda|, n): Fig. 5's
// system with 2 modes per direction, no damping, to 1.5e-10 (bound 1e-9); a stiff random 5-link
// chain (2 modes per direction, stiffnesses 1e9 apart) to 1.9e-8 (bound 5e-8: the differences'
// noise over that spread; central differences with 6e-6 steps gave 7.3e-6).
double spectrumAsymmetry(const Linearization& lin, double n) {
  const Eigen::VectorXcd lambda = testing::eigenvalues(lin.A);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    double nearest = INFINITY;
    for (Eigen::Index j = 0; j < lambda.size(); ++j)
      nearest = std::min(nearest, std::abs(lambda[j] + std::conj(lambda[i])));
    worst = std::max(worst, nearest / std::max(std::abs(lambda[i]), n));
  }
  return worst;
}

TEST(Modes, ConservativeSpectrumIsSymmetric) {
  SystemSpec fig5 = testing::stss3(20000.0, 2, FirstLinkMode::kPinned);
  fig5.links[1].tether.damping = 0.0;
  std::mt19937 rng(11);
  SystemSpec chain = testing::constantChain(rng, 5, 2);
  chain.orbit.first_link = FirstLinkMode::kPinned;
  chain.orbit.eccentricity = 0.0;  // (on an elliptic orbit nothing is at rest in L)
  for (LinkSpec& l : chain.links) {
    l.tether.damping = 0.0;
    l.initial = LinkInitial();
  }
  for (const auto& [spec, bound] : {std::pair{fig5, 1e-9}, std::pair{chain, 5e-8}}) {
    const Model model = compile(spec);
    const Equilibrium e = findEquilibrium(model, 0.0, initialState(model));
    ASSERT_TRUE(e.converged) << e.message;
    const Linearization lin = linearize(model, 0.0, e.y);
    const double worst = spectrumAsymmetry(lin, model.orbit.meanMotion());
    std::printf("%s: %zd eigenvalues, spectrum symmetric to %.2e\n", spec.name.c_str(),
                lin.A.rows(), worst);
    EXPECT_LT(worst, bound) << spec.name;
  }
}

// A's fourth-order differences (T 51, steps 3e-3 of each size) against central differences
// with steps of 6e-6, through the same relative coordinates, on Fig. 5's system: they agree to
// the central differences' noise, the derivative's rounding (about 1e-10 of an entry, the
// residual floor of theory.md 12.4) over 6e-6: 1.7e-5 of each column's largest entry (or 1e-6
// of A's largest), measured 9.4e-6; the truncation of either is far below.
TEST(Modes, JacobianAgreesWithSmallStepCentralDifferences) {
  SystemSpec s = testing::stss3(20000.0, 2, FirstLinkMode::kPinned);
  s.links[1].tether.damping = 0.0;
  const Model model = compile(s);
  const double n = model.orbit.meanMotion();
  const Equilibrium e = findEquilibrium(model, 0.0, initialState(model));
  ASSERT_TRUE(e.converged) << e.message;
  const Linearization lin = linearize(model, 0.0, e.y);
  Workspace ws(model);
  computePositions(model, ws, 0.0, e.y.data());
  const detail::OrbitalFrame F = detail::orbitalFrameAt(ws.data().orbit_state);
  const detail::RelativeLayout rl = detail::relativeLayout(model, e.y, n);
  const int nz = static_cast<int>(lin.A.cols());
  const double floor = 1e-6 * lin.A.cwiseAbs().maxCoeff();  // (a nearly neutral column is noise)
  double column_error = 0.0;
  for (int i = 0; i < nz; ++i) {
    const double h = 6e-6 * rl.scale[i];
    VecX z = VecX::Zero(nz);
    const auto at = [&](double step) {
      z[i] = step;
      return detail::relativeRate(model, ws, rl, F, 0.0, e.y, z);
    };
    const VecX col = (at(h) - at(-h)) / (2.0 * h);
    column_error = std::max(column_error, (col - lin.A.col(i)).cwiseAbs().maxCoeff() /
                                              std::max(col.cwiseAbs().maxCoeff(), floor));
  }
  std::printf("fourth-order (3e-3) against central (6e-6) differences: %.2e of a column\n",
              column_error);
  EXPECT_LT(column_error, 1.7e-5);
}

// The largest difference of A's columns from central differences with steps of 6e-6 of each
// size (the reference of JacobianAgreesWithSmallStepCentralDifferences); with `only`, of that
// column alone, with a step of 1e-6 `width`.
double columnError(const Model& model, const VecX& y, const Linearization& lin,
                   const std::string& only = "", double width = 0.0) {
  const double n = model.orbit.meanMotion();
  Workspace ws(model);
  computePositions(model, ws, 0.0, y.data());
  const detail::OrbitalFrame F = detail::orbitalFrameAt(ws.data().orbit_state);
  const detail::RelativeLayout rl = detail::relativeLayout(model, y, n);
  const int nz = static_cast<int>(lin.A.cols());
  const double floor = 1e-6 * lin.A.cwiseAbs().maxCoeff();
  double error = 0.0;
  for (int i = 0; i < nz; ++i) {
    if (!only.empty() && rl.names[i] != only) continue;
    const double h = only.empty() ? 6e-6 * rl.scale[i] : 1e-6 * width;
    VecX z = VecX::Zero(nz);
    const auto at = [&](double step) {
      z[i] = step;
      return detail::relativeRate(model, ws, rl, F, 0.0, y, z);
    };
    const VecX col = (at(h) - at(-h)) / (2.0 * h);
    const double e =
        (col - lin.A.col(i)).cwiseAbs().maxCoeff() / std::max(col.cwiseAbs().maxCoeff(), floor);

    error = std::max(error, e);
  }
  return error;
}

std::filesystem::path scenarioFile(const char* name) {
  return std::filesystem::path(TETHYS_SOURCE_DIR) / "scenarios" / name;
}

// A tension reel holding 20 km at rest (ldot = 0) with 0.05 N of Coulomb friction smoothed over
// v_c = 1e-3 m/s: its slope F_c / v_c = 50 N s/m is 25 times the viscous 2 N s/m. Steps of
// 3e-3 l n (0.07 m/s) took a secant of the tanh, 1/70 of that slope (T 51a); the steps within
// 1e-2 v_c agree with central differences of 1e-9 m/s along the reel's rate (measured 2e-8).
TEST(Modes, CoulombFrictionIsDifferentiatedWithinItsSmoothingSpeed) {
  const LoadedScenario sc = loadScenario(
      scenarioFile("stss-3body-tension-deployment.yaml").string(),
      {"links.tether.tether.length.length_m=20000", "links.tether.tether.reel.initial_rate_m_s=0",
       "links.tether.tether.reel.law.commanded_length=20000"});
  const Model model = compileScenario(sc);
  const VecX y = scenarioInitialState(sc, model);
  const Linearization lin = linearize(model, 0.0, y);
  EXPECT_TRUE(lin.steps_across_limits.empty());
  const double e = columnError(model, y, lin, "tether.reel_rate", 1e-3);
  std::printf("Coulomb friction at rest: A's reel-rate column against small differences %.2e\n", e);
  EXPECT_LT(e, 1e-6);
}

// A rate reel retrieving 20 km at its commanded rate (the rate limit raised to 10 m/s), its
// servo's acceleration (cmd - ldot) / tau within its clip at the state but not 3e-3 of a size
// away (a reel-rate step of 0.07 m/s over tau = 100 s, a pitch step through k_p l n):
// the steps stay on the clip's side of the state (T 51a), no limit is reported active, and A
// agrees with the small differences.
TEST(Modes, StepsStayOnTheStateSideOfAServoClip) {
  // The servo's acceleration at the state with the clip out of the way, then the clip 7e-4 m/s^2
  // beyond it (a reel-rate step of 2h moves it by 1.4e-3 m/s^2).
  const std::string file = scenarioFile("stss-3body-controlled-retrieval.yaml").string();
  // The reel's rate is iterated onto its command (ldot += tau lddot), so that the servo's
  // acceleration at the state is small.
  double rate = -5.5, a0 = 1.0;
  std::vector<std::string> sets = {"links.tether.tether.reel.max_rate_m_s=10", "",
                                   "links.tether.tether.reel.max_accel_m_s2=1"};
  for (int it = 0; it < 30 && std::abs(a0) > 1e-4; ++it) {
    sets[1] = "links.tether.tether.reel.initial_rate_m_s=" + std::to_string(rate);
    const LoadedScenario free_servo = loadScenario(file, sets);
    const Model model = compileScenario(free_servo);
    const VecX y = scenarioInitialState(free_servo, model);
    VecX ydot(model.stateSize());
    Workspace ws(model);
    ASSERT_TRUE(evaluateDerivative(model, ws, 0.0, y.data(), ydot.data()));
    a0 = ydot[model.links[1].layout.reel_rate.start];
    rate += 100.0 * a0;
  }
  ASSERT_LT(std::abs(a0), 1e-4);
  sets.back() = "links.tether.tether.reel.max_accel_m_s2=" + std::to_string(std::abs(a0) + 7e-4);
  const LoadedScenario sc = loadScenario(file, sets);
  const Model model = compileScenario(sc);
  const VecX y = scenarioInitialState(sc, model);
  const Linearization lin = linearize(model, 0.0, y);
  EXPECT_TRUE(lin.active_limits.empty()) << lin.active_limits.front();
  EXPECT_TRUE(lin.steps_across_limits.empty());
  const double e = columnError(model, y, lin);
  std::printf("servo near its clip: A against small differences %.2e of a column\n", e);
  EXPECT_LT(e, 1.7e-5);
  // At the scenario's own start the command (5.4 m/s) is clipped to 3 m/s and the servo's
  // acceleration to 5e-4 m/s^2: both limits hold, and are reported.
  const LoadedScenario start =
      loadScenario(scenarioFile("stss-3body-controlled-retrieval.yaml").string());
  const Model start_model = compileScenario(start);
  const Linearization held = linearize(start_model, 0.0, scenarioInitialState(start, start_model));
  ASSERT_EQ(held.active_limits.size(), 2u);
  EXPECT_EQ(held.active_limits[0], "tether: reel rate command at its lower limit");
  EXPECT_EQ(held.active_limits[1], "tether: reel acceleration at its lower limit");
}

TEST(Modes, BadStatesAreRefused) {
  const Model model = compile(testing::loneBody(400e3));
  VecX y = initialState(model);
  EXPECT_THROW(linearize(model, 0.0, y.head(y.size() - 1)), std::invalid_argument);
  y[0] = std::nan("");
  EXPECT_THROW(linearize(model, 0.0, y), std::invalid_argument);
}

}  // namespace
}  // namespace tethys
