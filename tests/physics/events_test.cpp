// Events (docs/theory.md 7.1): a condition's crossing located on the dense output against its
// closed-form time, times and delays fired exactly, a condition that never fires, a repeatable
// crossing against the libration period, and events refused with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../support/paper_systems.hpp"
#include "tethys/errors.hpp"
#include "tethys/events.hpp"
#include "tethys/model.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

EventSpec conditionEvent(const std::string& name, const std::string& when, bool stop) {
  EventSpec e;
  e.name = name;
  e.trigger = EventTrigger::kCondition;
  e.condition = parseEventCondition(when);
  if (stop)
    e.actions = {EventAction::stop()};
  else
    e.actions = {};
  return e;
}

// The STSS paying out at 1 m/s from 1 km (a rigid tether: the length is the profile's).
Model deploying() {
  SystemSpec s = testing::stss3(1000.0, 0, FirstLinkMode::kPinned);
  s.links[1].tether.length = Profile::linear(1000.0, 2000.0, 1000.0);
  return compile(s);
}

struct EventRun {
  SimulationResult result;
  double last_output = -1.0;
};

EventRun runWith(const Model& model, std::vector<EventSpec> events, double duration,
                 double dt = 10.0) {
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = dt;
  sim.events = std::move(events);
  EventRun r;
  SimulationCallbacks cb;
  cb.output = [&r](double t, const double*) {
    r.last_output = t;
    return true;
  };
  r.result = simulate(model, sim, initialState(model), cb);
  return r;
}

// l(t) = 1000 + t crosses 1234.5678 m at t = 234.5678 s: located to the bisection's 1e-9 s; the
// run stops there, complete, with its last output at the crossing.
TEST(Events, ALengthThresholdFiresAtItsClosedFormTime) {
  const EventRun r =
      runWith(deploying(), {conditionEvent("full", "tether.length_m >= 1234.5678", true)}, 900.0);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(r.result.events.size(), 1u);
  const FiredEvent& f = r.result.events[0];
  std::printf("fired at %.12f s (closed form 234.5678), length %.12f m\n", f.time, f.value);
  EXPECT_EQ(f.name, "full");
  EXPECT_TRUE(f.stopped);
  EXPECT_NEAR(f.time, 234.5678, 2e-9);
  EXPECT_NEAR(f.value, 1234.5678, 2e-9);  // (1 m/s)
  EXPECT_EQ(r.result.stopped_by_event, "full");
  EXPECT_FALSE(r.result.stopped_early);
  EXPECT_EQ(r.last_output, f.time);
}

// Never met: the run goes to its end, no event fired.
TEST(Events, AConditionThatNeverHoldsNeverFires) {
  const EventRun r =
      runWith(deploying(), {conditionEvent("never", "tether.length_m >= 1e6", true)}, 300.0);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  EXPECT_TRUE(r.result.events.empty());
  EXPECT_EQ(r.last_output, 300.0);
}

// A comparison that holds at t = 0 fires there, once even if repeatable (it fires again only
// after going back to the other side, which a growing length never does).
TEST(Events, AComparisonThatHoldsAtTheStartFiresThereOnce) {
  EventSpec e = conditionEvent("long", "tether.length_m >= 500", false);
  e.once = false;
  const EventRun r = runWith(deploying(), {e}, 100.0);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(r.result.events.size(), 1u);
  EXPECT_EQ(r.result.events[0].time, 0.0);
  EXPECT_EQ(r.result.events[0].value, 1000.0);
  EXPECT_EQ(r.last_output, 100.0);
}

// A time fires at its time exactly (no output there: between two), an `after` at its delay, and
// one with no delay with it; the last of them stops the run.
TEST(Events, TimesAndDelaysFireExactly) {
  EventSpec at;
  at.name = "at";
  at.time = 123.456;
  EventSpec same;
  same.name = "same";
  same.trigger = EventTrigger::kAfter;
  same.after = "at";
  EventSpec later = same;
  later.name = "later";
  later.delay = 40.0;
  later.actions = {EventAction::stop()};
  const EventRun r = runWith(deploying(), {later, at, same}, 900.0);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(r.result.events.size(), 3u);
  EXPECT_EQ(r.result.events[0].name, "at");
  EXPECT_EQ(r.result.events[0].time, 123.456);
  EXPECT_EQ(r.result.events[1].name, "same");
  EXPECT_EQ(r.result.events[1].time, 123.456);
  EXPECT_EQ(r.result.events[2].name, "later");
  EXPECT_EQ(r.result.events[2].time, 123.456 + 40.0);
  EXPECT_EQ(r.last_output, 123.456 + 40.0);
}

// A rigid 2 km tether pinned to the circular orbit librates in pitch at sqrt(3) n less O(l / r)
// (theory.md 12; Fig. 5's libration): "crosses 0 upward", repeatable, fires once a period.
TEST(Events, ARepeatableCrossingFiresOncePerLibration) {
  SystemSpec s = testing::stss3(2000.0, 0, FirstLinkMode::kPinned);
  s.links[1].initial.pitch = 1.0 * kDegToRad;
  s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
  s.links[2].rigid.center_of_mass.setZero();
  s.links[2].rigid.inertia_cm = Vec3(1, 1, 1).asDiagonal();
  const Model model = compile(s);
  EventSpec e = conditionEvent("upward", "tether.pitch_deg crosses 0 upward", false);
  e.once = false;
  const double period = 2.0 * kPi / (std::sqrt(3.0) * model.orbit.meanMotion());
  const EventRun r = runWith(model, {e}, 4.5 * period, 60.0);
  ASSERT_TRUE(r.result.ok) << r.result.error;
  ASSERT_EQ(r.result.events.size(), 4u);
  for (size_t i = 1; i < r.result.events.size(); ++i) {
    const double measured = r.result.events[i].time - r.result.events[i - 1].time;
    std::printf("libration %zu: %.6f s, %.6f of 2 pi / (sqrt(3) n); pitch there %.3g deg\n", i,
                measured, measured / period, r.result.events[i].value);
    EXPECT_NEAR(measured / period, 1.0, 1e-3) << i;    // (measured 1 + 3.7e-4: l / r is 3e-4)
    EXPECT_NEAR(r.result.events[i].value, 0.0, 1e-9);  // [deg] at the crossing
  }
}

// Refused before the run with what is wrong.
TEST(Events, WrongEventsAreRefused) {
  const Model model = deploying();
  auto error = [&](std::vector<EventSpec> events) {
    return runWith(model, events, 10.0).result.error;
  };
  EXPECT_NE(error({conditionEvent("x", "tether.lenght_m >= 1", true)})
                .find("no column 'tether.lenght_m' in this run's time series"),
            std::string::npos);
  EventSpec orphan;
  orphan.name = "orphan";
  orphan.trigger = EventTrigger::kAfter;
  orphan.after = "nobody";
  orphan.actions = {EventAction::stop()};
  EXPECT_NE(error({orphan}).find("no event named 'nobody'"), std::string::npos);
  EventSpec a = orphan, b = orphan;
  a.name = "a", a.after = "b", b.name = "b", b.after = "a";
  EXPECT_NE(error({a, b}).find("in a circle never fire"), std::string::npos);
  EXPECT_THROW(parseEventCondition("tether.length_m => 3"), EventConditionError);
  EXPECT_THROW(parseEventCondition("tether.length_m crosses 3 sideways"), EventConditionError);
  EXPECT_THROW(parseEventCondition("tether.length_m >= three"), EventConditionError);
}

}  // namespace
}  // namespace tethys
