// Events (include/tethys/events.hpp, src/integrate/events.hpp; docs/theory.md 7.1).
#include "integrate/events.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

#include "chain/length_equation.hpp"
#include "chain/passes.hpp"
#include "integrate/model_changes.hpp"
#include "mechanics/links.hpp"
#include "tethys/errors.hpp"

namespace tethys {

bool ParameterAssignment::setPath(const std::string& path) {
  const size_t dot = path.find('.', 6);
  if (path.rfind("links.", 0) != 0 || dot == std::string::npos || dot == 6 ||
      dot + 1 >= path.size())
    return false;
  link = path.substr(6, dot - 6);
  key = path.substr(dot + 1);
  return true;
}

const char* actionName(ActionKind a) {
  switch (a) {
    case ActionKind::kStop:
      return "stop";
    case ActionKind::kLock:
      return "lock";
    case ActionKind::kUnlock:
      return "unlock";
    case ActionKind::kSet:
      return "set";
    case ActionKind::kRelease:
      return "release";
    case ActionKind::kCut:
      return "cut";
    case ActionKind::kStick:
      return "stick";
    case ActionKind::kCurrentOff:
      return "current_off";
    case ActionKind::kCurrentOn:
      return "current_on";
    case ActionKind::kSlip:
      return "slip";
  }
  return "";
}

EventCondition parseEventCondition(const std::string& text) {
  // Tokens separated by spaces: QUANTITY OP NUMBER, or QUANTITY crosses NUMBER upward|downward.
  std::vector<std::pair<std::string, size_t>> tokens;
  for (size_t i = 0; i < text.size();) {
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    const size_t begin = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    tokens.emplace_back(text.substr(begin, i - begin), begin);
  }
  const auto fail = [&](const std::string& msg, size_t offset) {
    throw EventConditionError{msg, offset};
  };
  const std::string form =
      "expected 'QUANTITY OP NUMBER' (OP one of >=, >, <=, <) or 'QUANTITY crosses NUMBER "
      "upward|downward'";
  if (tokens.size() < 3) fail(form, text.size());
  EventCondition c;
  c.quantity = tokens[0].first;
  const std::string& op = tokens[1].first;
  const bool crosses = op == "crosses";
  if (crosses ? tokens.size() != 4 : tokens.size() != 3)
    fail(form, tokens[std::min<size_t>(tokens.size() - 1, 3)].second);
  if (op == ">=")
    c.crossing = Crossing::kAtLeast;
  else if (op == ">")
    c.crossing = Crossing::kAbove;
  else if (op == "<=")
    c.crossing = Crossing::kAtMost;
  else if (op == "<")
    c.crossing = Crossing::kBelow;
  else if (!crosses)
    fail("unknown comparison '" + op + "'; " + form, tokens[1].second);
  const std::string& number = tokens[2].first;
  char* end = nullptr;
  c.threshold = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(c.threshold))
    fail("expected a finite number, got '" + number + "'", tokens[2].second);
  if (crosses) {
    const std::string& dir = tokens[3].first;
    if (dir == "upward")
      c.crossing = Crossing::kUpward;
    else if (dir == "downward")
      c.crossing = Crossing::kDownward;
    else
      fail("expected 'upward' or 'downward', got '" + dir + "'", tokens[3].second);
  }
  return c;
}

namespace detail {

namespace {

std::string eventKey(size_t i, const char* what) {
  return "events[" + std::to_string(i) + "]" + (what[0] ? std::string(".") + what : "");
}

// The condition holds on this side of the threshold (g = quantity - threshold).
bool satisfied(Crossing c, double g) {
  switch (c) {
    case Crossing::kAtLeast:
    case Crossing::kUpward:
      return g >= 0.0;
    case Crossing::kAbove:
      return g > 0.0;
    case Crossing::kAtMost:
    case Crossing::kDownward:
      return g <= 0.0;
    case Crossing::kBelow:
      return g < 0.0;
  }
  return false;
}

}  // namespace

double bisectCrossing(double lo, double hi,
                      const std::function<bool(double t, const double* y)>& holds,
                      const DenseState& dense) {
  while (hi - lo > 1e-9 + 4.0 * std::numeric_limits<double>::epsilon() * hi) {
    const double mid = 0.5 * (lo + hi);
    const double* y = nullptr;
    if (!dense(mid, y)) break;
    (holds(mid, y) ? hi : lo) = mid;
  }
  return hi;
}

namespace {

// A reel event as its reel's state places it: an end's threshold and the length its lock
// holds (max_length for the tie-off, whose condition fires above; min_length for the reeled-in
// end, below), a stick's crossing against the way the reel slips (its rate falls through 0
// paying out, rises through it reeling in). A slip's margin crosses 0 upward.
void placeAtReel(EventSpec& e, const TetherModel& tm) {
  EventAction& action = e.actions[0];
  if (action.switchesCurrent()) {
    const LibrationLimit& limit = tm.current.libration_limit;  // (T 83a: in degrees)
    e.condition.threshold =
        (action.kind == ActionKind::kCurrentOff ? limit.off_above : limit.on_below) / kDegToRad;
  } else if (action.kind == ActionKind::kLock) {
    e.condition.threshold =
        e.condition.crossing == Crossing::kAbove ? tm.reel.max_length : tm.reel.min_length;
    action.hold_length = e.condition.threshold;
  } else if (action.kind == ActionKind::kStick) {
    e.condition.crossing = tm.slip_direction > 0 ? Crossing::kDownward : Crossing::kUpward;
  }
}

// Armed as the reel's state lets it fire: the ends and the stick while it moves, a slip while it
// is stuck; none while it is locked. A switched current's off while it is on, and on while off.
bool reelEventArmed(const EventSpec& e, const TetherModel& tm) {
  if (e.actions[0].kind == ActionKind::kCurrentOff) return !tm.current_off;
  if (e.actions[0].kind == ActionKind::kCurrentOn) return tm.current_off;
  if (tm.reel_locked) return false;
  return e.actions[0].kind == ActionKind::kSlip ? tm.reel_stuck : !tm.reel_stuck;
}

}  // namespace

std::vector<EventSpec> reelEvents(const Model& model) {
  std::vector<EventSpec> out;
  const auto add = [&](const LinkModel& lm, const char* suffix, const char* quantity,
                       Crossing crossing, EventAction action) {
    EventSpec e;
    e.name = lm.name + suffix;
    e.trigger = EventTrigger::kCondition;
    e.condition.quantity = lm.name + quantity;
    e.condition.crossing = crossing;
    e.once = false;
    e.actions = {std::move(action)};
    placeAtReel(e, lm.tether);
    out.push_back(std::move(e));
  };
  for (const LinkModel& lm : model.links) {
    if (lm.switchedCurrent()) {  // (T 83a)
      add(lm, ".current_off", ".libration_amplitude_deg", Crossing::kAbove,
          EventAction::currentOff(lm.name));
      add(lm, ".current_on", ".libration_amplitude_deg", Crossing::kBelow,
          EventAction::currentOn(lm.name));
    }
    if (!lm.controlledReel()) continue;
    // (past the end, not at it: a reel let go at its end moves off it without firing; an elastic
    // end stop holds it instead, T 79)
    if (!(lm.tether.reel.end_stiffness > 0.0))
      add(lm, ".tie_off", ".length_m", Crossing::kAbove, EventAction::lock(lm.name));
    add(lm, ".reeled_in", ".length_m", Crossing::kBelow, EventAction::lock(lm.name));
    if (!lm.tether.reel.latches()) continue;
    add(lm, ".stick", ".length_rate_m_s", Crossing::kDownward, EventAction::stick(lm.name));
    add(lm, ".slip_out", ".slip_margin_n", Crossing::kAbove, EventAction::slip(lm.name, 1));
    if (!lm.tether.reel.paysOutOnly())
      add(lm, ".slip_in", ".slip_margin_n", Crossing::kAbove, EventAction::slip(lm.name, -1));
  }
  return out;
}

void validateBeadTethers(const Model& model, const SimulationSpec& sim) {  // (theory.md 15.6)
  const auto bead = std::find_if(model.links.begin(), model.links.end(),
                                 [](const LinkModel& lm) { return lm.isBeads(); });
  if (bead == model.links.end()) return;
  for (size_t i = 0; i < sim.events.size(); ++i)
    for (size_t j = 0; j < sim.events[i].actions.size(); ++j)
      if (sim.events[i].actions[j].changesModel())
        throw SpecError(eventKey(i, ("actions[" + std::to_string(j) + "]").c_str()),
                        "a model with a bead tether ('" + bead->name +
                            "') takes no changes of the model (lock, unlock, set, release, cut) "
                            "yet: only stops");
}

void validateEvents(const Model& model, const std::vector<EventSpec>& events) {
  if (events.empty()) return;
  const OutputTable table(model, events);
  std::set<std::string> reel_own;  // (the reels' own events: their ends, sticks and slips)
  for (const EventSpec& e : reelEvents(model)) reel_own.insert(e.name);
  std::set<std::string> names;
  for (size_t i = 0; i < events.size(); ++i) {
    const EventSpec& e = events[i];
    if (e.name.empty()) throw SpecError(eventKey(i, "name"), "an event needs a name");
    if (!names.insert(e.name).second)
      throw SpecError(eventKey(i, "name"), "event '" + e.name + "' is named twice");
    if (reel_own.count(e.name))
      throw SpecError(eventKey(i, "name"), "'" + e.name +
                                               "' is the name of a reel's own event (docs/"
                                               "scenario.md, \"Reels\"): name the event otherwise");
    if (e.trigger == EventTrigger::kTime && !(e.time >= 0.0 && std::isfinite(e.time)))
      throw SpecError(eventKey(i, "time_s"), "the time must be a finite number >= 0");
    if (e.trigger == EventTrigger::kAfter && !(e.delay >= 0.0 && std::isfinite(e.delay)))
      throw SpecError(eventKey(i, "after.delay_s"), "the delay must be a finite number >= 0");
    if (!e.once && e.trigger != EventTrigger::kCondition)
      throw SpecError(eventKey(i, "once"), "only a condition (`when`) can fire more than once");
    if (e.trigger == EventTrigger::kCondition && table.index(e.condition.quantity) < 0) {
      std::string best;
      size_t best_d = std::numeric_limits<size_t>::max();
      for (const std::string& c : table.columns()) {
        size_t d = 0;  // the shared prefix: the nearest has the shortest rest after it
        while (d < c.size() && d < e.condition.quantity.size() && c[d] == e.condition.quantity[d])
          ++d;
        if (c.size() - d < best_d) best_d = c.size() - d, best = c;
      }
      throw SpecError(eventKey(i, "when"), "no column '" + e.condition.quantity +
                                               "' in this run's time series (docs/scenario.md, "
                                               "\"Outputs\"); the nearest is '" +
                                               best + "'");
    }
  }
  // The changes of the model, each on the model as the events before it in the list left it
  // (their usual order in time: phases); a run that fires them in another order checks them
  // again there (theory.md 7.3).
  Model changed = model;
  for (size_t i = 0; i < events.size(); ++i)
    for (size_t j = 0; j < events[i].actions.size(); ++j) {
      const EventAction& a = events[i].actions[j];
      if (!a.changesModel()) continue;
      const std::string key = eventKey(i, ("actions[" + std::to_string(j) + "]").c_str());
      try {
        changed = changedModel(changed, a, 0.0);
      } catch (const SpecError& e) {
        throw SpecError(
            key + "." +
                (a.kind == ActionKind::kSet ? "set." + e.where() : std::string(actionName(a.kind))),
            e.message());
      }
    }
  for (size_t i = 0; i < events.size(); ++i) {
    if (events[i].trigger != EventTrigger::kAfter) continue;
    // An `after` chain ends at an event of another kind, or it never fires.
    std::set<std::string> seen{events[i].name};
    const EventSpec* e = &events[i];
    while (e->trigger == EventTrigger::kAfter) {
      const auto it = std::find_if(events.begin(), events.end(),
                                   [&](const EventSpec& o) { return o.name == e->after; });
      if (it == events.end() && reel_own.count(e->after)) break;  // (a reel's own event)
      if (it == events.end())
        throw SpecError(eventKey(i, "after.event"), "no event named '" + e->after + "'");
      if (!seen.insert(it->name).second)
        throw SpecError(eventKey(i, "after.event"),
                        "'after' events that wait for each other in a circle never fire");
      e = &*it;
    }
  }
}

EventMonitor::EventMonitor(const Model& model, const std::vector<EventSpec>& events,
                           const Model& original, const LoadFunction& loads,
                           const ControlFunction& control)
    : reel_events_(reelEvents(original)),
      model_(&model),
      table_(model, events),
      ws_(model, loads, control) {
  for (const EventSpec& e : events) {
    Armed a;
    a.spec = &e;
    a.armed = e.trigger != EventTrigger::kAfter;
    a.at = e.time;
    if (e.trigger == EventTrigger::kCondition) a.column = table_.index(e.condition.quantity);
    has_conditions_ = has_conditions_ || a.column >= 0;
    events_.push_back(a);
  }
  for (const EventSpec& e : reel_events_) {
    Armed a;
    a.spec = &e;
    events_.push_back(a);
  }
  for (size_t i = 0; i < reel_events_.size(); ++i) placeReelEvent(i);
}

void EventMonitor::placeReelEvent(size_t i) {
  EventSpec& e = reel_events_[i];
  Armed& a = events_[events_.size() - reel_events_.size() + i];  // (they follow the run's own)
  const int k = model_->linkIndex(e.actions[0].link);
  const bool current = e.actions[0].switchesCurrent();
  a.reel =
      k >= 0 && (current ? model_->links[k].switchedCurrent() : model_->links[k].controlledReel())
          ? k
          : -1;
  // Not once its tether was cut (its reel is gone).
  a.armed = a.reel >= 0 && reelEventArmed(e, model_->links[k].tether);
  if (a.reel >= 0) placeAtReel(e, model_->links[k].tether);  // (a `set` may move an end)
}

double EventMonitor::reelValue(const Armed& a, double t, const double* y) {
  const LinkModel& lm = model_->links[a.reel];
  const EventAction& action = a.spec->actions[0];
  if (action.kind == ActionKind::kLock)
    return *lm.layout.reel_length.of(y) - a.spec->condition.threshold;
  if (action.kind == ActionKind::kStick) return *lm.layout.reel_rate.of(y);
  if (action.switchesCurrent()) {
    computePositions(*model_, ws_, t, y);  // (the libration's amplitude, T 83a)
    computeVelocities(*model_, ws_, y);
    const double amplitude = librationAmplitude(libration(ws_.link(a.reel), ws_.referenceOrbit()),
                                                model_->orbit.meanMotion());
    return amplitude / kDegToRad - a.spec->condition.threshold;
  }
  // A slip: the stuck reel's f_l at lddot = 0 and its command, of an evaluation (T 76).
  ydot_.resize(model_->stateSize());
  evaluateDerivative(*model_, ws_, t, y, ydot_.data());
  return slipMargin(lm.tether, lengthForce(*model_, ws_, a.reel),
                    ws_.data().links[a.reel].tether.reel_force_command, action.direction);
}

double EventMonitor::value(const Armed& a, double t, const double* y) {
  if (a.reel >= 0) return reelValue(a, t, y);
  OutputState continued = state_;  // (the pitch continued from t_)
  table_.row(*model_, ws_, t, y, row_, &continued);
  return row_[a.column] - a.spec->condition.threshold;
}

void EventMonitor::conditionsAt(double t, const double* y, OutputState& state,
                                std::vector<double>& g) {
  if (has_conditions_) table_.row(*model_, ws_, t, y, row_, &state);
  g.assign(events_.size(), 0.0);
  for (size_t i = 0; i < events_.size(); ++i) {
    const Armed& a = events_[i];
    // (from the state, no row; a slip's evaluation or a libration's amplitude only while armed)
    if (a.reel >= 0) {
      const EventAction& action = a.spec->actions[0];
      const bool evaluates = action.kind == ActionKind::kSlip || action.switchesCurrent();
      g[i] = a.armed || !evaluates ? reelValue(a, t, y) : 0.0;
    } else if (a.column >= 0)
      g[i] = row_[a.column] - a.spec->condition.threshold;
  }
}

void EventMonitor::evaluateAll(double t, const double* y) {
  std::vector<double> g;
  conditionsAt(t, y, state_, g);
  for (size_t i = 0; i < events_.size(); ++i) {
    Armed& a = events_[i];
    a.g = g[i];
    // A reel at its end (held there to rounding) when it is let go: moving out further is a
    // crossing (it stops again at once), moving back in is not.
    if (a.reel >= 0 && a.spec->actions[0].kind == ActionKind::kLock)
      a.g =
          a.spec->condition.crossing == Crossing::kAbove ? std::min(a.g, 0.0) : std::max(a.g, 0.0);
  }
  t_ = t;
}

FiredEvent EventMonitor::fire(Armed& a, double t, double value) {
  a.done = a.spec->once;
  FiredEvent f;
  f.name = a.spec->name;
  f.time = t;
  f.value = value;
  f.actions = a.spec->actions;
  for (const EventAction& act : a.spec->actions) {
    f.stopped = f.stopped || act.kind == ActionKind::kStop;
    f.changed_model = f.changed_model || act.changesModel();
  }
  for (Armed& o : events_)  // what waits for it starts its delay
    if (o.spec->trigger == EventTrigger::kAfter && o.spec->after == a.spec->name && !o.done) {
      o.armed = true;
      o.at = t + o.spec->delay;
    }
  return f;
}

std::vector<FiredEvent> EventMonitor::start(double t0, const double* y0) {
  evaluateAll(t0, y0);
  std::vector<FiredEvent> fired;
  // (a repeatable one fires once here, however often the run looks again after a change)
  std::vector<bool>& fired_here = fired_at_start_;
  fired_here.resize(events_.size(), false);
  // Repeated: an `after` with no delay fires with its event.
  for (bool again = true; again;) {
    again = false;
    for (size_t i = 0; i < events_.size(); ++i) {
      Armed& a = events_[i];
      if (!a.armed || a.done || fired_here[i] ||
          (!fired.empty() && (fired.back().stopped || fired.back().changed_model)))
        continue;
      const EventSpec& e = *a.spec;
      const bool now = e.trigger == EventTrigger::kCondition
                           ? e.condition.crossing != Crossing::kUpward &&
                                 e.condition.crossing != Crossing::kDownward &&
                                 satisfied(e.condition.crossing, a.g)
                           : a.at <= t0;
      if (!now) continue;
      fired.push_back(fire(a, t0, a.column >= 0 || a.reel >= 0 ? a.g + e.condition.threshold : t0));
      fired_here[i] = true;  // (repeatable: then waits to cross back)
      again = true;
    }
  }
  return fired;
}

std::vector<FiredEvent> EventMonitor::step(double t0, double t1, const double* y1,
                                           const Dense& dense) {
  std::vector<FiredEvent> fired;
  double lo = t0;
  std::vector<double> g1;
  bool have_g1 = false;
  OutputState state1;  // at t1, continued from t_
  // (after a stop or a change of the model the step's end is not the run's)
  const auto interrupted = [&] {
    return !fired.empty() && (fired.back().stopped || fired.back().changed_model);
  };
  while (!interrupted()) {
    // The earliest firing in (lo, t1]: a time exactly, a crossing by bisection to 1e-9 s.
    int best = -1;
    double best_t = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < events_.size(); ++i) {
      Armed& a = events_[i];
      if (!a.armed || a.done) continue;
      if (a.column < 0 && a.reel < 0) {
        if (a.at <= t1 && a.at >= lo && a.at < best_t) best = static_cast<int>(i), best_t = a.at;
        continue;
      }
      if (!have_g1) {  // every condition's quantity at t1, once per step (with continuity)
        state1 = state_;
        conditionsAt(t1, y1, state1, g1);
        have_g1 = true;
      }
      const Crossing c = a.spec->condition.crossing;
      if (satisfied(c, a.g) || !satisfied(c, g1[i])) continue;
      const double at = bisectCrossing(
          lo, t1, [&](double t, const double* y) { return satisfied(c, value(a, t, y)); }, dense);
      if (at < best_t) best = static_cast<int>(i), best_t = at;
    }
    if (best < 0) break;
    Armed& a = events_[best];
    double v = best_t;
    const double* y = y1;
    if (best_t < t1 && !dense(best_t, y)) y = y1;  // (the step's end if the output fails)
    if (a.column >= 0 || a.reel >= 0) v = value(a, best_t, y) + a.spec->condition.threshold;
    fired.push_back(fire(a, best_t, v));
    // Every condition from the firing on: its quantity there (a fired repeatable one is then
    // on its satisfied side and waits to cross back).
    evaluateAll(best_t, y);
    lo = best_t;
    have_g1 = false;
  }
  if (fired.empty() && have_g1) {  // the step's end, as computed: every condition there
    for (size_t i = 0; i < events_.size(); ++i) events_[i].g = g1[i];
    state_ = std::move(state1);
    t_ = t1;
  } else if (!interrupted()) {
    evaluateAll(t1, y1);
  }
  return fired;
}

void EventMonitor::changeModel(const Model& model, double t, const double* y) {
  model_ = &model;  // (the columns stay the run's: a change keeps them, theory.md 7.3-7.4)
  ws_ = Workspace(model, ws_.loadFunction(), ws_.controlFunction());
  for (size_t i = 0; i < reel_events_.size(); ++i) placeReelEvent(i);
  evaluateAll(t, y);
}

std::vector<FiredEvent> EventMonitor::slipsAt(double t, const double* y) {
  for (Armed& a : events_)
    if (a.armed && a.reel >= 0 && a.spec->actions[0].kind == ActionKind::kSlip && a.g > 0.0)
      return {fire(a, t, a.g)};
  return {};
}

EventsProgress EventMonitor::progress() const {
  EventsProgress p;
  p.t = t_;
  p.angles = angleHistory(state_);
  for (const Armed& a : events_) p.events.push_back({a.spec->name, a.armed, a.done, a.at, a.g});
  return p;
}

void EventMonitor::restore(const EventsProgress& p) {
  if (p.events.size() != events_.size())
    throw std::invalid_argument("the saved run has " + std::to_string(p.events.size()) +
                                " events, the scenario " + std::to_string(events_.size()));
  for (size_t i = 0; i < events_.size(); ++i) {
    const EventProgress& e = p.events[i];
    if (e.name != events_[i].spec->name)
      throw std::invalid_argument("the saved run's event " + std::to_string(i + 1) + " is '" +
                                  e.name + "', the scenario's '" + events_[i].spec->name + "'");
    events_[i].armed = e.armed;
    events_[i].done = e.done;
    events_[i].at = e.at;
    events_[i].g = e.g;
  }
  t_ = p.t;
  state_ = continuedFrom(p.angles);
}

}  // namespace detail
}  // namespace tethys
