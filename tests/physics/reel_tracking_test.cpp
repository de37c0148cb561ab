// The tracking law (docs/theory.md 5.3, T 78): a reel follows a reference length. Under tension
// control its error obeys e'' + k_r n e' + k_l n^2 e = 0 for a point mass on a massless line
// (the law cancels the gravity gradient, centrifugal and Coriolis terms with the libration
// measured), above and below the deployer alike; under rate control the servo's closed loop
// e'' + e' / tau + (k_l n / tau) e = 0. Checked against the closed-form responses.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "../support/reduced_dumbbell.hpp"
#include "../support/spectra.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

constexpr double kReference = 1000.0;  // [m]

// e(t) of e'' + a e' + b e = 0 from (e0, e0'), any roots (complex or real, distinct).
double secondOrder(double a, double b, double e0, double e0dot, double t) {
  const std::complex<double> d = std::sqrt(std::complex<double>(a * a - 4.0 * b));
  const std::complex<double> s1 = 0.5 * (-a + d), s2 = 0.5 * (-a - d);
  // e = c1 e^{s1 t} + c2 e^{s2 t}, c1 + c2 = e0, s1 c1 + s2 c2 = e0dot
  const std::complex<double> c1 = (e0dot - s2 * e0) / (s1 - s2), c2 = e0 - c1;
  return std::real(c1 * std::exp(s1 * t) + c2 * std::exp(s2 * t));
}

struct Tracked {
  std::vector<double> t, l;
  SimulationResult result;
};
Tracked trackedRun(const SystemSpec& s, double duration, double interval) {
  const Model model = compile(s);
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = interval;
  sim.rtol = sim.atol = 1e-11;
  Tracked out;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    out.t.push_back(t);
    out.l.push_back(y[model.links[1].layout.reel_length.start]);
    return true;
  };
  out.result = simulate(model, sim, initialState(model), cb);
  return out;
}

// The largest difference of a run's error from 50 m at rest on the tension loop e'' + n e' +
// stiffness n^2 e = stiffness n^2 offset (k_r = 1) [m].
double fromClosedLoop(const Tracked& run, double n, double stiffness, double offset) {
  double worst = 0.0;
  for (size_t i = 0; i < run.t.size(); ++i) {
    const double e = offset + secondOrder(n, stiffness * n * n, 50.0 - offset, 0.0, run.t[i]);
    worst = std::max(worst, std::abs(run.l[i] - kReference - e));
  }
  return worst;
}

// The dumbbell from l(0) at rest on a tension reel tracking l_ref = 1 km, k_l = 2, k_r = 1, its
// tether of 1e-7 kg/m.
SystemSpec trackingDumbbell(double l0) {
  return testing::trackingDumbbell(l0, kReference);
}

// The 1 km dumbbell (reduced_dumbbell.hpp: a point-like 500 kg tip on a light rigid line from a
// pinned platform) on a tension reel tracking l_ref = 1 km from l(0) = 1050 m at rest, with
// k_l = 2, k_r = 1 (roots n (-0.5 +- 1.32 i)): above its deployer, and hanging below it. The
// law's gravity gradient is the tidal term's, 3 n^2 l; the exact one at the tip's radius r +- l
// differs by -+3 n^2 l^2 / r (above, below), which with l = l_ref + e adds -+6 (l_ref / r) n^2 e
// to the loop and holds it at an offset: e'' + k_r n e' + (k_l +- 6 l_ref / r) n^2 e =
// -+3 n^2 l_ref^2 / r (e_ss = -+0.22 m). The error follows that closed loop over two orbits to
// 1e-4 of e(0) (measured 3.8e-5 above, 3.0e-5 below: the tether's own mass, 2e-7 of the tip's,
// and the terms of order (l / r)^2).
TEST(Tracking, ATensionReelsErrorFollowsItsClosedLoopAboveAndBelow) {
  for (const bool below : {false, true}) {
    SystemSpec s = trackingDumbbell(kReference + 50.0);
    if (below) s.links[1].initial.pitch = kPi;
    const Model model = compile(s);
    const double n = model.orbit.meanMotion(), r = model.orbit.semiMajorAxis();
    const double sign = below ? -1.0 : 1.0;  // (the tip inward of the platform: -)
    const double stiffness = 2.0 + sign * 6.0 * kReference / r;
    const double offset = -sign * 3.0 * kReference * kReference / (r * stiffness);
    const Tracked run = trackedRun(s, 4.0 * kPi / n, 10.0);
    ASSERT_TRUE(run.result.ok) << run.result.error;
    const double worst = fromClosedLoop(run, n, stiffness, offset);
    std::printf(
        "%s: the error's largest difference from the closed loop %.3g m (offset %.4f m), "
        "at the end %.4g m\n",
        below ? "below" : "above", worst, offset, run.l.back() - kReference);
    EXPECT_LT(worst, 1e-4 * 50.0);
  }
}

// The same loop with an integral (T 78a, k_r = 2, k_i = 1): the error e, its rate and X = n chi
// (chi = int e dt, a state of the run) obey, in tau = n t,
//   e'' + k_r e' + (k_l +- 6 l_ref / r) e + k_i X = -+3 l_ref^2 / r,   X' = e,
// whose steady state is e = 0 (X = -+3 l_ref^2 / (r k_i)): the integral takes out the offset the
// proportional loop keeps (the cubic s^3 + 2 s^2 + 2 s + 1 has the roots -1, -0.5 +- 0.866 i).
// Over four orbits the run's error follows that closed loop to 1e-4 of e(0), above and below,
// and ends within 1e-3 m of 0 where the proportional loop holds -+0.22 m.
TEST(Tracking, AnIntegralTakesOutTheSteadyErrorAboveAndBelow) {
  for (const bool below : {false, true}) {
    SystemSpec s = trackingDumbbell(kReference + 50.0);
    if (below) s.links[1].initial.pitch = kPi;
    TrackingLaw& law = s.links[1].tether.reel.law.tracking;
    law.rate_gain = 2.0;
    law.integral_gain = 1.0;
    const Model model = compile(s);
    ASSERT_EQ(model.links[1].layout.reel_integral.size, 1);
    const double n = model.orbit.meanMotion(), r = model.orbit.semiMajorAxis();
    const double sign = below ? -1.0 : 1.0;
    const double K = 2.0 + sign * 6.0 * kReference / r;
    const double c = -sign * 3.0 * kReference * kReference / r;  // [m]
    Eigen::Matrix3d A;
    A << 0.0, 1.0, 0.0, -K, -2.0, -1.0, 1.0, 0.0, 0.0;
    const Eigen::Vector3d steady(0.0, 0.0, c / 1.0);
    const testing::LinearResponse loop(A, Eigen::Vector3d(50.0, 0.0, 0.0) - steady);
    for (int i = 0; i < 3; ++i)
      std::printf("root %.4f %+.4f i (n)\n", loop.roots()[i].real(), loop.roots()[i].imag());
    const Tracked run = trackedRun(s, 8.0 * kPi / n, 10.0);
    ASSERT_TRUE(run.result.ok) << run.result.error;
    double worst = 0.0;
    for (size_t i = 0; i < run.t.size(); ++i) {
      const double e = loop.at(n * run.t[i])[0] + steady[0];
      worst = std::max(worst, std::abs(run.l[i] - kReference - e));
    }
    const double end = run.l.back() - kReference;
    std::printf(
        "%s: the error's largest difference from the closed loop %.3g m, at the end %.3g m\n",
        below ? "below" : "above", worst, end);
    EXPECT_LT(worst, 1e-4 * 50.0);
    EXPECT_LT(std::abs(end), 1e-3);
  }
}

// The tension loop of the first test sampled at a period T (T 78b: the law run at k T, its force
// held between): a zero-order hold lags the loop by about T / 2, so the error's largest
// difference from the continuous run falls in proportion to T: at T = 40, 20 and 10 s (a 135th
// of the loop's period and less) it halves with each halving (ratios within 10 % of 2).
TEST(Tracking, ASampledLawConvergesToTheContinuousOne) {
  const Tracked continuous = trackedRun(trackingDumbbell(kReference + 50.0), 4000.0, 10.0);
  ASSERT_TRUE(continuous.result.ok) << continuous.result.error;
  std::vector<double> worst;
  for (const double period : {40.0, 20.0, 10.0}) {
    SystemSpec s = trackingDumbbell(kReference + 50.0);
    s.links[1].tether.reel.law.sample_period = period;
    const Model model = compile(s);
    ASSERT_EQ(model.links[1].layout.reel_held.size, 1);
    const Tracked run = trackedRun(s, 4000.0, 10.0);
    ASSERT_TRUE(run.result.ok) << run.result.error;
    ASSERT_EQ(run.l.size(), continuous.l.size());
    double w = 0.0;
    for (size_t i = 0; i < run.l.size(); ++i) w = std::max(w, std::abs(run.l[i] - continuous.l[i]));
    std::printf("T = %g s: largest difference from the continuous law %.4g m\n", period, w);
    worst.push_back(w);
  }
  EXPECT_NEAR(worst[0] / worst[1], 2.0, 0.2);
  EXPECT_NEAR(worst[1] / worst[2], 2.0, 0.2);
}

// A sampled run continued from its checkpoint in the middle of a hold (at 1230 s, between the
// samples at 1200 and 1260 s) ends where the unsplit run does, to the bit: the held command is
// in the state, the samples are the run's stops whatever its end (theory.md 7.2, T 78b).
TEST(Tracking, ASampledRunContinuesToTheBit) {
  SystemSpec s = trackingDumbbell(kReference + 50.0);
  s.links[1].tether.reel.law.sample_period = 60.0;
  s.links[1].tether.reel.law.tracking.integral_gain = 0.5;
  const Model model = compile(s);
  SimulationSpec whole;
  whole.duration = 3000.0;
  whole.output_interval = 10.0;
  SimulationSpec first = whole;
  first.duration = 1230.0;
  const SimulationResult a = simulate(model, whole, initialState(model), {});
  const SimulationResult b = simulate(model, first, initialState(model), {});
  ASSERT_TRUE(a.ok && b.ok && a.checkpoint && b.checkpoint);
  const SimulationResult c = simulate(model, whole, *b.checkpoint, {});
  ASSERT_TRUE(c.ok && c.checkpoint) << c.error;
  EXPECT_EQ(c.checkpoint->t, a.checkpoint->t);
  for (int i = 0; i < model.stateSize(); ++i)
    EXPECT_EQ(c.checkpoint->y[i], a.checkpoint->y[i]) << i;
}

// A set may change the integral's gain, not remove its state (T 78a): to 2 the run goes on, to 0
// it stops at the event, naming the reason.
TEST(Tracking, ASetKeepsTheIntegralsState) {
  SystemSpec s = trackingDumbbell(kReference + 50.0);
  s.links[1].tether.reel.law.tracking.integral_gain = 1.0;
  const Model model = compile(s);
  for (const double gain : {2.0, 0.0}) {
    ParameterAssignment a{"tether", "tether.reel.law.integral_gain", {}};
    a.value.number = gain;
    EventSpec e;
    e.name = "retune";
    e.time = 100.0;
    e.actions = {EventAction::assign({a})};
    SimulationSpec sim;
    sim.duration = 200.0;
    sim.events = {e};
    const SimulationResult r = simulate(model, sim, initialState(model), {});
    std::printf("k_i -> %g: %s\n", gain, r.ok ? "ok" : r.error.c_str());
    EXPECT_EQ(r.ok, gain != 0.0);
    if (gain == 0.0) EXPECT_NE(r.error.find("integral state"), std::string::npos) << r.error;
  }
}

// A heavy line: 50 kg of tether on the 1 km dumbbell (a tenth of the tip's mass). The law's
// terms of the deployed line (its tidal and libration terms at half its mass, its inertia at all
// of it, the exit's flux, T 78) keep the error on the same closed loop, with the offset and the
// stiffening of the exact tidal term over the tip and the line (-3 n^2 (m l^2 + rho l^3 / 3) /
// r, and its derivative in l), to 3e-4 of e(0) (measured 1.0e-2 m, most of it a constant
// 8e-3 m: the offset's terms of higher order). The same law with the line's inertia at a third
// of its mass is 1.5 m off, with the flux at rho ldot^2 0.049 m: the terms are the model's.
TEST(Tracking, AHeavyLinesTermsKeepTheErrorOnItsClosedLoop) {
  SystemSpec s = trackingDumbbell(kReference + 50.0);
  s.links[1].tether.density = 0.05;
  const Model model = compile(s);
  const double n = model.orbit.meanMotion(), r = model.orbit.semiMajorAxis();
  const double tip = testing::kDumbbellTipMass, line = 0.05 * kReference;
  // (the exact tidal term's excess, -3 n^2 x^2 / r at distance x, over the line and the tip)
  const double excess = -3.0 * (tip + line / 3.0) * kReference * kReference / r;
  const double inertia = tip + line;
  const double stiffness = 2.0 + 6.0 * (tip + 0.5 * line) * kReference / (r * inertia);
  const double offset = excess / (inertia * stiffness);
  const Tracked run = trackedRun(s, 4.0 * kPi / n, 10.0);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  const double worst = fromClosedLoop(run, n, stiffness, offset);
  std::printf(
      "heavy line: the error's largest difference from the closed loop %.3g m (offset "
      "%.4f m)\n",
      worst, offset);
  EXPECT_LT(worst, 3e-4 * 50.0);
}

// A stationary spool's capstan brake tracks by its wraps: they give the tension the law commands
// (T 77 inverted) while the tether slips out. From 950 m at rest towards l_ref = 1 km it slips at
// once, its error follows the tension reel's closed loop (above: e'' + k_r n e' + (k_l + 6 l_ref
// / r) n^2 e = -3 n^2 l_ref^2 / r), overshoots, and where the loop would reel it back in (e' = 0
// at t = pi / omega_d, omega_d = n sqrt(k_l + 6 l_ref / r - k_r^2 / 4)) the spool, which cannot
// rewind, sticks and holds the overshoot: the stick to 0.1 s and the held length to 1e-4 of
// e(0) of the closed loop's.
TEST(Tracking, ACapstanTracksByItsWrapsAndHoldsWhereItCannotRewind) {
  SystemSpec s = trackingDumbbell(kReference - 50.0);
  ReelSpec& reel = s.links[1].tether.reel;
  reel.brake = ReelBrake::kCapstan;
  reel.capstan.unwinding_tension = 0.05;
  reel.capstan.friction_coefficient = 0.2;
  const Model model = compile(s);
  const double n = model.orbit.meanMotion(), r = model.orbit.semiMajorAxis();
  const double stiffness = 2.0 + 6.0 * kReference / r;
  const double offset = -3.0 * kReference * kReference / (r * stiffness);
  const double t_stop = kPi / (n * std::sqrt(stiffness - 0.25));
  const Tracked run = trackedRun(s, 4000.0, 1.0);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  ASSERT_EQ(run.result.events.size(), 2u);
  EXPECT_EQ(run.result.events[0].name, "tether.slip_out");
  EXPECT_EQ(run.result.events[0].time, 0.0);
  EXPECT_EQ(run.result.events[1].name, "tether.stick");
  const double held = offset + secondOrder(n, stiffness * n * n, -50.0 - offset, 0.0, t_stop);
  std::printf("sticks at %.6g s (closed loop %.6g s), holds %.6g m (%.6g m)\n",
              run.result.events[1].time, t_stop, run.l.back() - kReference, held);
  EXPECT_NEAR(run.result.events[1].time, t_stop, 0.1);
  EXPECT_NEAR(run.l.back() - kReference, held, 1e-4 * 50.0);
}

// A rate reel tracking a uniform pay-out at 1 m/s from 1 km, started on it, stays on it to the
// integration's tolerance; where the reference stops at 1.3 km (its rate jumps to 0) the error
// e(0) = 0, e'(0) = 1 m/s follows the servo's closed loop e'' + e' / tau + (k_l n / tau) e = 0
// (tau = 100 s, k_l = 4: real roots), as the servo is kinematic: to 1e-7 m.
TEST(Tracking, ARateReelFollowsItsServosClosedLoop) {
  SystemSpec s = testing::reeledDumbbell(ReelMode::kRate, kReference);
  ReelSpec& reel = s.links[1].tether.reel;
  reel.initial_rate = 1.0;
  reel.servo_time_constant = 100.0;
  reel.max_accel = 1.0;
  reel.law.kind = ReelLawKind::kTracking;
  reel.law.tracking.reference = Profile::linear(kReference, kReference + 300.0, 300.0);
  reel.law.tracking.length_gain = 4.0;
  const Model model = compile(s);
  const double n = model.orbit.meanMotion(), tau = 100.0;
  const Tracked run = trackedRun(s, 3000.0, 10.0);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  double on = 0.0, after = 0.0;
  for (size_t i = 0; i < run.t.size(); ++i) {
    const double t = run.t[i];
    if (t <= 300.0) {
      on = std::max(on, std::abs(run.l[i] - (kReference + t)));
    } else {
      const double e = secondOrder(1.0 / tau, 4.0 * n / tau, 0.0, 1.0, t - 300.0);
      after = std::max(after, std::abs(run.l[i] - (kReference + 300.0) - e));
    }
  }
  std::printf("on the reference: %.3g m; after it stops: %.3g m from the closed loop\n", on, after);
  EXPECT_LT(on, 1e-7);
  EXPECT_LT(after, 1e-7);
}

}  // namespace
}  // namespace tethys
