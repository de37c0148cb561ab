// A reel actuator's first-order lag (docs/theory.md 5.3, T 78c): the command the reel applies is
// a state u, u' = (clip(u_cmd) - u) / tau_a, started at the command of t = 0. Checked against the
// closed form of a servo behind the lag and against the reduced dumbbell (T 27) under the
// tracking law with the same lag, and the run's energy balance with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>

#include "../support/invariant_record.hpp"
#include "../support/reduced_dumbbell.hpp"
#include "../support/spec_refusal.hpp"
#include "tethys/invariants.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

struct Sampled {
  std::vector<double> t, l, ldot, applied;  // [s], [m], [m/s], the applied command
  SimulationResult result;
};
Sampled lagRun(const Model& model, double duration, double interval, ControlFunction law = {}) {
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = interval;
  sim.rtol = sim.atol = 1e-11;
  Sampled out;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    const LinkLayout& L = model.links[1].layout;
    out.t.push_back(t);
    out.l.push_back(*L.reel_length.of(y));
    out.ldot.push_back(*L.reel_rate.of(y));
    out.applied.push_back(L.reel_lagged.empty() ? 0.0 : *L.reel_lagged.of(y));
    return true;
  };
  out.result = simulate(model, sim, initialState(model), cb, {}, law);
  return out;
}

// A rate reel at 1 m/s whose law commands 2 m/s from t = 0, behind a lag of tau_a = 30 s and
// its servo of tau = 10 s (T 22): the lag starts at the default command, the present 1 m/s
// (an actuator at rest with its command), so u = v1 + (v0 - v1) e^(-t / tau_a) and
//   ldot = v1 + (v0 - v1) (tau_a e^(-t / tau_a) - tau e^(-t / tau)) / (tau_a - tau),
//   l = l0 + v1 t + (v0 - v1) (tau_a^2 (1 - e^(-t / tau_a)) - tau^2 (1 - e^(-t / tau))) / (tau_a -
//   tau)
// (the accelerations stay below 1/30 m/s^2, within the servo's 1 m/s^2: no clip). Over 300 s
// the run's u, ldot and l follow them to 1e-8 m/s and 1e-6 m.
TEST(ActuatorLag, ARateCommandReachesTheReelThroughTheLagAndTheServo) {
  SystemSpec s = testing::reeledDumbbell(ReelMode::kRate, 1000.0);
  ReelSpec& reel = s.links[1].tether.reel;
  reel.initial_rate = 1.0;
  reel.servo_time_constant = 10.0;
  reel.actuator_lag = 30.0;
  const Model model = compile(s);
  ASSERT_EQ(model.links[1].layout.reel_lagged.size, 1);
  const ControlFunction law = [](double, const Model&, const Workspace&,
                                 std::vector<ActuatorCommand>& commands) {
    commands[1].reel_rate = 2.0;
  };
  const Sampled run = lagRun(model, 300.0, 5.0, law);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  const double v0 = 1.0, v1 = 2.0, ta = 30.0, tau = 10.0;
  double worst_u = 0.0, worst_rate = 0.0, worst_l = 0.0;
  for (size_t i = 0; i < run.t.size(); ++i) {
    const double t = run.t[i], ea = std::exp(-t / ta), es = std::exp(-t / tau);
    const double u = v1 + (v0 - v1) * ea;
    const double rate = v1 + (v0 - v1) * (ta * ea - tau * es) / (ta - tau);
    const double l =
        1000.0 + v1 * t + (v0 - v1) * (ta * ta * (1 - ea) - tau * tau * (1 - es)) / (ta - tau);
    worst_u = std::max(worst_u, std::abs(run.applied[i] - u));
    worst_rate = std::max(worst_rate, std::abs(run.ldot[i] - rate));
    worst_l = std::max(worst_l, std::abs(run.l[i] - l));
  }
  std::printf("from the closed forms: u %.3g m/s, ldot %.3g m/s, l %.3g m\n", worst_u, worst_rate,
              worst_l);
  EXPECT_LT(worst_u, 1e-8);
  EXPECT_LT(worst_rate, 1e-8);
  EXPECT_LT(worst_l, 1e-6);
}

// The lag follows the command within the range (no wind-up): a tension reel commanded 5 N over
// its 2 N limit applies 2 N (1 - e^(-t / tau_a)) from the default 0 N, never more, and a brake
// force beyond a motor's limit alike.
TEST(ActuatorLag, TheLagFollowsTheCommandWithinTheRange) {
  SystemSpec s = testing::reeledDumbbell(ReelMode::kTension, 1000.0);
  ReelSpec& reel = s.links[1].tether.reel;
  reel.max_tension = 2.0;
  reel.actuator_lag = 50.0;
  const Model model = compile(s);
  const ControlFunction law = [](double, const Model&, const Workspace&,
                                 std::vector<ActuatorCommand>& commands) {
    commands[1].reel_force = 5.0;
  };
  const Sampled run = lagRun(model, 200.0, 10.0, law);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  double worst = 0.0;
  for (size_t i = 0; i < run.t.size(); ++i) {
    worst = std::max(worst, std::abs(run.applied[i] - 2.0 * (1.0 - std::exp(-run.t[i] / 50.0))));
    EXPECT_LE(run.applied[i], 2.0);
  }
  std::printf("the applied force from 2 N (1 - e^(-t/50 s)): %.3g N\n", worst);
  EXPECT_LT(worst, 1e-9);
}

// The 1 km dumbbell's tension tracking loop (k_l = 2, k_r = 1: reel_tracking_test) behind a lag
// of tau_a = 0.2 / n on its brake force, against the reduced planar model (T 27, exact
// point-mass gravity) under the same law, the same lag and the same start (the lag at the law's
// command of t = 0), by RK4 in 0.5 s steps. The lag couples the loop to the libration the law
// leaves undamped and pumps it: its linearization (theory.md T 78c) has the roots
// -4.28, -0.55 +- 2.14 i and +0.19 +- 1.19 i (n), so the run departs from the lag-free loop by
// 200 m and more within two orbits, and follows the reduced model with the lag to 1e-4 of
// e(0) = 50 m.
TEST(ActuatorLag, TheTrackingLoopWithALagFollowsTheReducedModel) {
  SystemSpec s = testing::trackingDumbbell(1050.0, 1000.0);
  ReelSpec& reel = s.links[1].tether.reel;
  const Model plain = compile(s);
  const double n = plain.orbit.meanMotion(), r0 = plain.orbit.semiMajorAxis();
  reel.actuator_lag = 0.2 / n;
  const Model model = compile(s);
  const double m = testing::kDumbbellTipMass, mass = model.links[1].tether.law_mass;
  const double rho = model.links[1].tether.density, ta = reel.actuator_lag;
  // The law (T 78) on the reduced model's state, as the run measures it.
  const auto command = [&](const testing::Planar& x) {
    const double c = std::cos(x.theta), w = x.thetadot + n;
    const double g = w * w - n * n + 3.0 * n * n * c * c, line = rho * x.l;
    const double wanted = -n * n * (2.0 * (x.l - 1000.0) + x.ldot / n);
    return (mass + 0.5 * line) * x.l * g - (mass + line) * wanted - 0.5 * rho * x.ldot * x.ldot;
  };
  const auto reduced = [&](bool lag, double duration) {
    testing::Planar x{1050.0, 0.0, 0.0, 0.0};
    double u = command(x);  // [N]
    std::vector<double> l{x.l};
    const double h = 0.5;
    const auto rates = [&](const testing::Planar& p, double f) {
      const double applied = lag ? f : command(p);
      return std::make_pair(testing::planarRates(p, n, m, applied, r0),
                            lag ? (command(p) - f) / ta : 0.0);
    };
    const auto axpy = [](const testing::Planar& a, double k, const testing::Planar& d) {
      return testing::Planar{a.l + k * d.l, a.ldot + k * d.ldot, a.theta + k * d.theta,
                             a.thetadot + k * d.thetadot};
    };
    const int steps = static_cast<int>(std::lround(duration / h));
    for (int i = 1; i <= steps; ++i) {
      const auto [k1, f1] = rates(x, u);
      const auto [k2, f2] = rates(axpy(x, h / 2, k1), u + h / 2 * f1);
      const auto [k3, f3] = rates(axpy(x, h / 2, k2), u + h / 2 * f2);
      const auto [k4, f4] = rates(axpy(x, h, k3), u + h * f3);
      const testing::Planar sum{k1.l + 2 * k2.l + 2 * k3.l + k4.l,
                                k1.ldot + 2 * k2.ldot + 2 * k3.ldot + k4.ldot,
                                k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta,
                                k1.thetadot + 2 * k2.thetadot + 2 * k3.thetadot + k4.thetadot};
      x = axpy(x, h / 6, sum);
      u += h / 6 * (f1 + 2 * f2 + 2 * f3 + f4);
      if (i % 20 == 0) l.push_back(x.l);  // (every 10 s)
    }
    return l;
  };
  const double duration = 4.0 * kPi / n;
  const double end = 10.0 * std::floor(duration / 10.0);
  const Sampled run = lagRun(model, end, 10.0);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  const std::vector<double> with_lag = reduced(true, end), without = reduced(false, end);
  ASSERT_EQ(with_lag.size(), run.l.size());
  double worst = 0.0, effect = 0.0;
  for (size_t i = 0; i < run.l.size(); ++i) {
    worst = std::max(worst, std::abs(run.l[i] - with_lag[i]));
    effect = std::max(effect, std::abs(with_lag[i] - without[i]));
  }
  std::printf("tau_a = %.1f s: from the reduced model %.3g m; the lag's effect %.3g m\n", ta, worst,
              effect);
  EXPECT_GT(effect, 200.0);
  EXPECT_LT(worst, 1e-4 * 50.0);
}

// The linearization of that loop (theory.md T 78c), in tau = n t with T = n tau_a, the lag's
// deficit d = (u_cmd - u) / (m n^2) and the pitch as theta l_ref: its roots at T = 0.2 are those
// quoted above, and the libration pair crosses into the right half-plane at T = 1/13 (0.0769,
// found by bisection): a shorter lag damps the libration, a longer one pumps it.
TEST(ActuatorLag, TheLinearizedLoopsRootsAndItsStabilityLimit) {
  const auto largestRealPart = [](double T, Eigen::VectorXcd* roots = nullptr) {
    const double kl = 2.0, kr = 1.0;
    Eigen::MatrixXd A(5, 5);                              // (e, e', d, theta l_ref, its rate)
    A << 0, 1, 0, 0, 0,                                   //
        -kl, -kr, 1, 0, 0,                                //
        -kr * kl, (kl - 1) - kr * kr, kr - 1 / T, -6, 0,  //
        0, 0, 0, 0, 1,                                    //
        0, -2, 0, -3, 0;
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
    if (roots) *roots = lambda;
    return lambda.real().maxCoeff();
  };
  Eigen::VectorXcd roots;
  largestRealPart(0.2, &roots);
  std::sort(roots.begin(), roots.end(),
            [](const std::complex<double>& a, const std::complex<double>& b) {
              return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
            });
  for (const auto& z : roots) std::printf("root %.4f %+.4f i\n", z.real(), z.imag());
  EXPECT_NEAR(roots[0].real(), -4.2756, 1e-4);
  EXPECT_NEAR(roots[1].real(), -0.5488, 1e-4);
  EXPECT_NEAR(std::abs(roots[1].imag()), 2.1380, 1e-4);
  EXPECT_NEAR(roots[3].real(), 0.1866, 1e-4);
  EXPECT_NEAR(std::abs(roots[3].imag()), 1.1854, 1e-4);
  double lo = 0.01, hi = 0.2;  // (stable at lo, not at hi)
  ASSERT_LT(largestRealPart(lo), 0.0);
  while (hi - lo > 1e-9) (largestRealPart(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
  std::printf("the libration is pumped from T = %.6f\n", lo);
  EXPECT_NEAR(lo, 1.0 / 13.0, 1e-6);
}

// The lag's brake force is the reel's force in the energy balance (the pinned platform's Jacobi
// balance E - n H_z of theory.md 8, its rate f_l ldot: T 23): the tracking loop of the test above
// over 2000 s closes it to 1e-8 of the reel's work.
TEST(ActuatorLag, TheEnergyBalanceClosesWithTheLag) {
  SystemSpec s = testing::trackingDumbbell(1050.0, 1000.0);
  s.links[1].tether.reel.actuator_lag = 150.0;
  const Model model = compile(s);
  ASSERT_EQ(energyCheck(model), EnergyCheck::kJacobiBalance);  // (pinned: theory.md 8)
  testing::InvariantRecord rec;
  const testing::InvariantRecord::Balance b =
      testing::energyBalanceOfRun(model, 2000.0, 0.5, 1e-11, "lagged reel", rec);
  EXPECT_GT(std::abs(b.work), 10.0);
  EXPECT_LT(b.residual, 1e-8 * std::abs(b.work));
}

// A set may retune the lag, not add or remove its state (T 78c; its layout is the run's).
TEST(ActuatorLag, RefusedWhereItCannotWork) {
  SystemSpec s = testing::reeledDumbbell(ReelMode::kRate, 1000.0);
  s.links[1].tether.reel.actuator_lag = -1.0;
  EXPECT_EQ(testing::refusalOf(s), "links.tether.tether.reel.actuator_lag_s");
  s.links[1].tether.reel.actuator_lag = 2e6;
  EXPECT_EQ(testing::refusalOf(s), "links.tether.tether.reel.actuator_lag_s");
}

}  // namespace
}  // namespace tethys
