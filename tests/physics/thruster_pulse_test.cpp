// On/off thrusters (docs/theory.md 5.8, T 80a): at every k T_c a thruster fires at F_max for
// T_c F_cmd / F_max, none if that is under its minimum on-time. Checked against the impulse of
// the throttled thruster it replaces (the same velocity at every period's end, the position
// ahead by the closed form of the pulses' earlier push), the minimum impulse bit, the sample
// under a control law, and a continuation from the middle of a pulse.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/spec_refusal.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

constexpr double kPeriod = 10.0;    // [s] T_c
constexpr double kMaxThrust = 1.0;  // [N]

// A free 1000 kg spherical body at 400 km at rest inertially, a thruster through its centre of
// mass along its x axis with the schedule `thrust` [N]; on/off at T_c = 10 s with a 0.5 s
// minimum on-time if `pulsed`.
SystemSpec thrusted(double thrust, bool pulsed) {
  SystemSpec s = testing::loneBody(400e3);
  s.links[0].rigid.inertia_cm = 300.0 * Mat3::Identity();
  s.links[0].initial.pitch = 0.0;
  s.links[0].initial.pitch_rate = -compile(s).orbit.meanMotion();  // (at rest inertially)
  ThrusterSpec th;
  th.name = "main";
  th.thrust = Profile::constant(thrust);
  th.max_thrust = kMaxThrust;
  if (pulsed) {
    th.pulse_period = kPeriod;
    th.min_on_time = 0.5;
  }
  s.links[0].rigid.thrusters = {th};
  return s;
}

struct Track {
  std::vector<Vec3> position, velocity;  // [m], [m/s] relative to the reference orbit, P
  SimulationResult result;
};
Track track(const SystemSpec& s, double duration, const ControlFunction& law = {}) {
  const Model model = compile(s);
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = kPeriod;
  sim.rtol = sim.atol = 1e-12;
  Track out;
  SimulationCallbacks cb;
  cb.output = [&](double, const double* y) {
    const LinkLayout& L = model.links[0].layout;
    out.position.push_back(Vec3::Map(L.root_position.of(y)));
    out.velocity.push_back(Vec3::Map(L.root_velocity.of(y)));
    return true;
  };
  out.result = simulate(model, sim, initialState(model), cb, {}, law);
  return out;
}

// 0.3 N as pulses of 1 N for 3 s of every 10 s, against 0.3 N throttled: the same impulse per
// period, so the same velocity at every period's end (to the gravity gradient's share over the
// position offset, n^2 dx t: 1e-3 of what is gained), and the position ahead by the pulses'
// earlier push, F_c T_c (T_c - t_on) / (2 m) per period along the thrust: after 10 periods
// 0.105 m, to 2 % (the gravity gradient's (n t)^2 ~ 1.3 % over 100 s). The throttled run gains
// a t (1 + (n t)^2 / 3) along the initial radial, where the gradient is 2 n^2: 0.0301279 m/s.
TEST(PulsedThruster, DeliversTheThrottledImpulseEveryPeriod) {
  const Track pulsed = track(thrusted(0.3, true), 100.0);
  const Track throttled = track(thrusted(0.3, false), 100.0);
  ASSERT_TRUE(pulsed.result.ok && throttled.result.ok) << pulsed.result.error;
  ASSERT_EQ(pulsed.position.size(), throttled.position.size());
  const size_t last = pulsed.position.size() - 1;
  const double gained = (throttled.velocity[last] - throttled.velocity[0]).norm();
  double worst_v = 0.0;
  for (size_t i = 0; i <= last; ++i)
    worst_v = std::max(worst_v, (pulsed.velocity[i] - throttled.velocity[i]).norm());
  const Vec3 ahead = pulsed.position[last] - throttled.position[last];
  const double want = 10.0 * 0.3 * kPeriod * (kPeriod - 3.0) / (2.0 * 1000.0);
  std::printf("velocity apart by %.3g of the %.4g m/s gained; ahead %.5g m against %.5g m\n",
              worst_v / gained, gained, ahead.norm(), want);
  const double nt = compile(thrusted(0.3, false)).orbit.meanMotion() * 100.0;
  EXPECT_NEAR(gained, 0.03 * (1.0 + nt * nt / 3.0), 1e-4 * 0.03);
  EXPECT_LT(worst_v, 1e-3 * gained);
  EXPECT_NEAR(ahead.norm(), want, 0.02 * want);
}

// The minimum impulse bit F_max t_min = 0.5 N s: 0.049 N asks for 0.49 s a period, under it, and
// gives no pulse at all (the run is the unthrusted one's, to the bit, with the same stops);
// 0.05 N asks for exactly 0.5 s and fires: at every period's end the velocity of 0.05 N
// throttled, to 1e-3 of the 3e-3 m/s gained (as above).
TEST(PulsedThruster, FiresNothingBelowItsMinimumImpulseBit) {
  const Track none = track(thrusted(0.0, true), 60.0);
  const Track below = track(thrusted(0.049, true), 60.0);
  const Track at = track(thrusted(0.05, true), 60.0);
  const Track throttled = track(thrusted(0.05, false), 60.0);
  ASSERT_TRUE(none.result.ok && below.result.ok && at.result.ok && throttled.result.ok);
  for (size_t i = 0; i < none.velocity.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(below.velocity[i][a], none.velocity[i][a]);
  const double gained = (throttled.velocity.back() - throttled.velocity.front()).norm();
  double worst = 0.0;
  for (size_t i = 0; i < at.velocity.size(); ++i)
    worst = std::max(worst, (at.velocity[i] - throttled.velocity[i]).norm());
  std::printf("at the bit: %.3g of the %.4g m/s gained from the throttled run\n", worst / gained,
              gained);
  EXPECT_NEAR(gained, 3e-3, 1e-5);
  EXPECT_LT(worst, 1e-3 * gained);
}

// A control law's command is what each sample reads (the first at t = 0 too): commanding 0.3 N
// on a thruster scheduled at 0 gives the run of the 0.3 N schedule to the bit.
TEST(PulsedThruster, SamplesTheControlLaw) {
  const ControlFunction law = [](double, const Model&, const Workspace&,
                                 std::vector<ActuatorCommand>& c) { c[0].thrust[0] = 0.3; };
  const Track commanded = track(thrusted(0.0, true), 60.0, law);
  const Track scheduled = track(thrusted(0.3, true), 60.0);
  ASSERT_TRUE(commanded.result.ok && scheduled.result.ok);
  for (size_t i = 0; i < commanded.velocity.size(); ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(commanded.velocity[i][a], scheduled.velocity[i][a]);
}

// A run continued from its checkpoint in the middle of a pulse (at 41.5 s, in the pulse of
// 40-43 s) ends where the unsplit run does, to the bit: the pulse's end is in the state and a
// stop of the continuation as of the original (theory.md 7.2, T 80a).
TEST(PulsedThruster, ARunContinuesFromTheMiddleOfAPulseToTheBit) {
  const Model model = compile(thrusted(0.3, true));
  SimulationSpec whole;
  whole.duration = 100.0;
  whole.output_interval = kPeriod;
  SimulationSpec first = whole;
  first.duration = 41.5;
  const SimulationResult a = simulate(model, whole, initialState(model), {});
  const SimulationResult b = simulate(model, first, initialState(model), {});
  ASSERT_TRUE(a.ok && b.ok && a.checkpoint && b.checkpoint);
  EXPECT_EQ(b.checkpoint->y[model.links[0].layout.pulse_end.start], 43.0);
  const SimulationResult c = simulate(model, whole, *b.checkpoint, {});
  ASSERT_TRUE(c.ok && c.checkpoint) << c.error;
  for (int i = 0; i < model.stateSize(); ++i)
    EXPECT_EQ(c.checkpoint->y[i], a.checkpoint->y[i]) << i;
}

// What cannot fire is refused: an on/off thruster without F_max, a minimum on-time beyond the
// period.
TEST(PulsedThruster, RefusedWhereItCannotWork) {
  SystemSpec s = thrusted(0.3, true);
  s.links[0].rigid.thrusters[0].max_thrust = std::numeric_limits<double>::infinity();
  EXPECT_EQ(testing::refusalOf(s), "links.body.rigid.thrusters.main.max_thrust_n");
  s = thrusted(0.3, true);
  s.links[0].rigid.thrusters[0].min_on_time = 11.0;
  EXPECT_EQ(testing::refusalOf(s), "links.body.rigid.thrusters.main.min_on_time_s");
}

}  // namespace
}  // namespace tethys
