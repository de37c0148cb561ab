// Continuing a run from its checkpoint (docs/theory.md 7.2): a run split in two anywhere (at a
// generic time, at an output time, at a profile's breakpoint, across events) equals the unsplit
// run to the bit with the explicit method, and to its tolerances with the implicit one; what
// does not fit is refused with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "run/run_state.hpp"
#include "tethys/checkpoint.hpp"
#include "tethys/model.hpp"
#include "tethys/outputs.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

// The rows of a run as the command line writes them (the angles continued from row to row).
struct Rows {
  std::vector<double> t;
  std::vector<std::vector<double>> values;
  SimulationResult result;
  OutputState last;  // the last row's shared state
};

SimulationCallbacks recording(const Model& model, const OutputTable& table, Workspace& ws,
                              Rows& rows) {
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    std::vector<double> row;
    table.row(model, ws, t, y, row, &rows.last);
    rows.t.push_back(t);
    rows.values.push_back(std::move(row));
    return true;
  };
  return cb;
}

Rows runNew(const Model& model, const SimulationSpec& sim, const VecX& y0) {
  const OutputTable table(model);
  Workspace ws(model);
  Rows rows;
  rows.result = simulate(model, sim, y0, recording(model, table, ws, rows));
  return rows;
}

// The continuation's rows, the angles continued from the saved run's last row.
Rows runOn(const Model& model, const SimulationSpec& sim, const RunCheckpoint& from,
           const AngleHistory& angles) {
  const OutputTable table(model);
  Workspace ws(model);
  Rows rows;
  rows.last = continuedFrom(angles);
  rows.result = simulate(model, sim, from, recording(model, table, ws, rows));
  return rows;
}

// The stss-3body deployment (one mode per direction, an offset, a pinned station) paying out at
// its 1.044 m/s for the first 600 s of a 1200 s run: a breakpoint at 600 s where the reel stops
// abruptly; the tether (tension-only) then goes slack while the subsatellite swings to a pitch
// of -32.8 deg and back.
struct Deployment {
  LoadedScenario scenario;
  Model model;
  VecX y0;
};
Deployment deployment(const std::vector<std::string>& more = {}) {
  std::vector<std::string> sets = {"links.tether.tether.length.duration_s=600",
                                   "links.tether.tether.length.to_m=826.4",
                                   "links.tether.tether.tension_only=true",
                                   "simulation.duration_s=1200", "simulation.output_interval_s=7"};
  sets.insert(sets.end(), more.begin(), more.end());
  Deployment d{loadScenario(TETHYS_SOURCE_DIR "/scenarios/stss-3body-deployment.yaml", sets),
               Model(), VecX()};
  d.model = compileScenario(d.scenario);
  d.y0 = scenarioInitialState(d.scenario, d.model);
  return d;
}

// The deployment's first 300 s, and where it ended.
Rows firstPart(const Deployment& d) {
  SimulationSpec part = d.scenario.spec.simulation;
  part.duration = 300.0;
  Rows first = runNew(d.model, part, d.y0);
  EXPECT_TRUE(first.result.checkpoint);
  return first;
}

// The unsplit run's rows against the first part's and then the continuation's (whose first
// row is the first part's last; the split's own row only if it is an output time of the
// unsplit run): every value to the bit.
void expectSameBits(const Rows& whole, const Rows& first, const Rows& second, double split) {
  ASSERT_TRUE(first.result.ok) << first.result.error;
  ASSERT_TRUE(second.result.ok) << second.result.error;
  ASSERT_FALSE(second.t.empty());
  EXPECT_EQ(second.t.front(), split);
  EXPECT_EQ(second.values.front(), first.values.back()) << "the continuation's first row";
  std::vector<double> t = first.t;
  std::vector<std::vector<double>> values = first.values;
  if (std::find(whole.t.begin(), whole.t.end(), split) == whole.t.end()) {
    t.pop_back();
    values.pop_back();
  }
  t.insert(t.end(), second.t.begin() + 1, second.t.end());
  values.insert(values.end(), second.values.begin() + 1, second.values.end());
  ASSERT_EQ(t.size(), whole.t.size()) << "split at " << split;
  long differing = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i], whole.t[i]);
    if (std::memcmp(values[i].data(), whole.values[i].data(), values[i].size() * sizeof(double)) !=
        0)
      ++differing;
  }
  EXPECT_EQ(differing, 0) << "rows that differ, split at " << split << " s";
}

TEST(Continuation, ExplicitSplitAnywhereEqualsTheUnsplitRunToTheBit) {
  const Deployment d = deployment();
  const SimulationSpec& sim = d.scenario.spec.simulation;
  const Rows whole = runNew(d.model, sim, d.y0);
  ASSERT_TRUE(whole.result.ok) << whole.result.error;
  ASSERT_TRUE(whole.result.checkpoint);
  EXPECT_EQ(whole.result.checkpoint->t, 1200.0);
  // (a generic time, an output time, the breakpoint, just after it, a whole orbit's share)
  for (double split : {123.456, 350.0, 600.0, 600.001, 1019.0}) {
    SimulationSpec part = sim;
    part.duration = split;
    const Rows first = runNew(d.model, part, d.y0);
    ASSERT_TRUE(first.result.checkpoint) << split;
    EXPECT_EQ(first.result.checkpoint->t, split);
    EXPECT_EQ(first.t.back(), split);
    const Rows second = runOn(d.model, sim, *first.result.checkpoint, angleHistory(first.last));
    expectSameBits(whole, first, second, split);
    std::printf("split at %g s: %zu + %zu rows, the continuation from t = %.9g s\n", split,
                first.t.size(), second.t.size(), first.result.checkpoint->t_step);
  }
}

// A free first link in the space environment (the EDT deorbit: J2-J4, the atmosphere, IGRF-14,
// a current by the ohmic law), whose reference orbit is re-based as the centre of mass drifts
// from it, and `auto` (explicit here, its record of the steps kept): split at a generic time and
// after a re-basing, the same rows to the bit.
TEST(Continuation, FreeFlightInTheEnvironmentEqualsTheUnsplitRunToTheBit) {
  const LoadedScenario sc =
      loadScenario(TETHYS_SOURCE_DIR "/scenarios/edt-deorbit.yaml",
                   {"simulation.duration_s=20000", "simulation.output_interval_s=60",
                    "simulation.integrator.method=auto", "simulation.rebase_distance_m=20"});
  const Model model = compileScenario(sc);
  const VecX y0 = scenarioInitialState(sc, model);
  const SimulationSpec& sim = sc.spec.simulation;
  const Rows whole = runNew(model, sim, y0);
  ASSERT_TRUE(whole.result.ok) << whole.result.error;
  ASSERT_GE(whole.result.rebases, 2) << "the test needs re-basings on both sides";
  for (double split : {4321.0, 15000.5}) {
    SimulationSpec part = sim;
    part.duration = split;
    const Rows first = runNew(model, part, y0);
    ASSERT_TRUE(first.result.checkpoint) << first.result.error;
    const Rows second = runOn(model, sim, *first.result.checkpoint, angleHistory(first.last));
    expectSameBits(whole, first, second, split);
    std::printf("free flight split at %g s: %ld + %ld re-basings (%ld unsplit)\n", split,
                first.result.rebases, second.result.rebases, whole.result.rebases);
  }
}

// Repeatable conditions (the tether's pitch crossing -30 deg on its way out and back), a time
// and an `after`: the firings of the two parts are the unsplit run's, at the same times to the
// bit.
TEST(Continuation, EventsFireAsInTheUnsplitRun) {
  Deployment d = deployment();
  std::vector<EventSpec> events(4);
  events[0].name = "out";
  events[0].trigger = EventTrigger::kCondition;
  events[0].condition = parseEventCondition("tether.pitch_deg crosses -30 downward");
  events[0].once = false;
  events[1] = events[0];
  events[1].name = "back";
  events[1].condition = parseEventCondition("tether.pitch_deg crosses -30 upward");
  events[2].name = "at";
  events[2].time = 700.0;
  events[3].name = "later";
  events[3].trigger = EventTrigger::kAfter;
  events[3].after = "out";
  events[3].delay = 100.0;
  SimulationSpec sim = d.scenario.spec.simulation;
  sim.events = events;
  const Rows whole = runNew(d.model, sim, d.y0);
  ASSERT_TRUE(whole.result.ok) << whole.result.error;
  ASSERT_EQ(whole.result.events.size(), 4u) << "at, out, later, back";
  const double out = whole.result.events[1].time;
  for (double split : {650.0, 700.0, out - 1e-3, out, out + 1e-3, 900.0}) {
    SimulationSpec part = sim;
    part.duration = split;
    const Rows first = runNew(d.model, part, d.y0);
    ASSERT_TRUE(first.result.checkpoint);
    const Rows second = runOn(d.model, sim, *first.result.checkpoint, angleHistory(first.last));
    expectSameBits(whole, first, second, split);
    std::vector<FiredEvent> both = first.result.events;
    both.insert(both.end(), second.result.events.begin(), second.result.events.end());
    ASSERT_EQ(both.size(), whole.result.events.size()) << "split at " << split;
    for (size_t i = 0; i < both.size(); ++i) {
      EXPECT_EQ(both[i].name, whole.result.events[i].name);
      EXPECT_EQ(both[i].time, whole.result.events[i].time) << both[i].name;
    }
  }
}

// The implicit method's predictor reads the last step's interpolant, which a continuation does
// not have (theory.md 7.2): its rows equal the unsplit run's to the integration's tolerances.
TEST(Continuation, ImplicitSplitEqualsTheUnsplitRunToItsTolerances) {
  const Deployment d = deployment({"simulation.integrator.method=implicit"});
  const SimulationSpec& sim = d.scenario.spec.simulation;
  const Rows whole = runNew(d.model, sim, d.y0);
  ASSERT_TRUE(whole.result.ok) << whole.result.error;
  const double split = 450.5;
  SimulationSpec part = sim;
  part.duration = split;
  const Rows first = runNew(d.model, part, d.y0);
  ASSERT_TRUE(first.result.checkpoint);
  EXPECT_TRUE(first.result.checkpoint->implicit);
  const Rows second = runOn(d.model, sim, *first.result.checkpoint, angleHistory(first.last));
  ASSERT_TRUE(second.result.ok) << second.result.error;
  // (450.5 s is not an output time: the parts' rows are the unsplit run's and the split's)
  ASSERT_EQ(first.t.size() + second.t.size() - 2, whole.t.size());
  const OutputTable table(d.model);
  const int pitch = table.index("tether.pitch_deg"), tension = table.index("tether.tension_base_n");
  double worst_pitch = 0.0, worst_tension = 0.0;
  for (size_t i = 1; i < second.t.size(); ++i) {
    const std::vector<double>& a = second.values[i];
    const std::vector<double>& b = whole.values[first.t.size() - 2 + i];
    ASSERT_EQ(second.t[i], whole.t[first.t.size() - 2 + i]);
    worst_pitch = std::max(worst_pitch, std::abs(a[pitch] - b[pitch]));
    worst_tension = std::max(worst_tension, std::abs(a[tension] - b[tension]));
  }
  std::printf("implicit, split at %g s: pitch %.3g deg, tension %.3g N apart\n", split, worst_pitch,
              worst_tension);
  // (measured 1.3e-7 deg and 1.2e-7 N, the scale of rtol = atol = 1e-9 on pitches of 30 deg
  // over 750 s; the bounds leave a factor of about 80)
  EXPECT_LT(worst_pitch, 1e-5);
  EXPECT_LT(worst_tension, 1e-5);
}

TEST(Continuation, WhatDoesNotFitIsRefused) {
  const Deployment d = deployment();
  const Rows first = firstPart(d);
  ASSERT_TRUE(first.result.checkpoint);
  SimulationSpec part = d.scenario.spec.simulation;
  part.duration = 300.0;
  const RunCheckpoint& c = *first.result.checkpoint;
  const auto refusal = [&](const SimulationSpec& sim, const RunCheckpoint& from) {
    const Rows r = runOn(d.model, sim, from, {});
    EXPECT_FALSE(r.result.ok);
    EXPECT_TRUE(r.t.empty()) << "no output from a refused continuation";
    return r.result.error;
  };
  EXPECT_NE(refusal(part, c).find("must be after it"), std::string::npos);
  SimulationSpec longer = d.scenario.spec.simulation;
  RunCheckpoint shorter = c;
  shorter.y.conservativeResize(c.y.size() - 1);
  EXPECT_NE(refusal(longer, shorter).find("entries, the model"), std::string::npos);
  RunCheckpoint broken = c;
  broken.y_step[0] = NAN;
  EXPECT_NE(refusal(longer, broken).find("not a run's"), std::string::npos);
  SimulationSpec implicit = longer;
  implicit.method = IntegratorMethod::kImplicit;
  EXPECT_NE(refusal(implicit, c).find("explicit"), std::string::npos);
  SimulationSpec with_event = longer;
  EventSpec e;
  e.name = "late";
  e.time = 1000.0;
  with_event.events = {e};
  EXPECT_NE(refusal(with_event, c).find("events"), std::string::npos);
}

// A state file is input like any other: cut short, with keys missing or values of the wrong
// kind, it is refused with the key; with values a run cannot have, the continuation refuses
// them or fails cleanly (under the sanitizers: without touching memory it must not).
TEST(Continuation, HostileStateFilesAreRefused) {
  const Deployment d = deployment();
  const Rows first = firstPart(d);
  ASSERT_TRUE(first.result.checkpoint);
  const SimulationSpec& sim = d.scenario.spec.simulation;
  const std::string text =
      stateJson(d.model, sim, {*first.result.checkpoint, angleHistory(first.last)});
  const SavedRun back = parseStateJson(text, "state.json", d.model, sim);
  EXPECT_EQ(back.checkpoint.y_step, first.result.checkpoint->y_step);  // (to the bit)
  EXPECT_EQ(back.checkpoint.h_step, first.result.checkpoint->h_step);
  int refused = 0;
  for (size_t cut = 0; cut < text.size(); cut += text.size() / 37 + 1) {
    EXPECT_THROW(parseStateJson(text.substr(0, cut), "state.json", d.model, sim), StateFileError);
    ++refused;
  }
  for (const char* key : {"\"format\"", "\"state_names\"", "\"settings\"", "\"t_s\"", "\"step\"",
                          "\"events\"", "\"stiffness\"", "\"rows_angles\""}) {
    std::string renamed = text;
    renamed.replace(renamed.find(key), std::strlen(key), "\"other\"");
    EXPECT_THROW(parseStateJson(renamed, "state.json", d.model, sim), StateFileError) << key;
    ++refused;
  }
  // Values of the wrong kind or out of any run's range, in place of the step's size.
  const std::string h = "\"h_s\": ";
  const size_t at = text.find(h) + h.size(), end = text.find_first_of(",\n", at);
  int failed = 0;
  for (const char* value : {"\"1\"", "null", "1e999", "-1.0", "1e300", "0", "[1]", "true"}) {
    const std::string changed = text.substr(0, at) + value + text.substr(end);
    try {
      const SavedRun s = parseStateJson(changed, "state.json", d.model, sim);
      const Rows r = runOn(d.model, sim, s.checkpoint, s.rows);
      if (!r.result.ok) ++failed;
    } catch (const StateFileError&) {
      ++refused;
    }
  }
  std::printf("%d state files refused, %d continuations failed with a reason\n", refused, failed);
  EXPECT_GE(failed, 1);  // (h = -1: refused by simulate)
}

}  // namespace
}  // namespace tethys
