// The run's events while it runs (private to the library; docs/theory.md 7.1): which are armed,
// where a condition's quantity crosses its threshold within a step (on the dense output), and
// the order in which they fire.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "tethys/checkpoint.hpp"
#include "tethys/events.hpp"
#include "tethys/outputs.hpp"

namespace tethys::detail {

/// The events of the model's controlled reels, all repeatable. For each, its end stops (docs/
/// theory.md 5.5): "NAME.tie_off" locks the reel where its length passes max_length (the
/// tether's end: it is tied off), "NAME.reeled_in" where it passes min_length (an unlock lets
/// the reel go again). For each latching reel (5.6), "NAME.stick" where its rate passes 0 against
/// the way it slips, and "NAME.slip_out" ("NAME.slip_in", not for a one-way reel) where the
/// force that holds it stuck exceeds what it can hold, paying out (reeling in; not for a reel
/// that pays out only). For each switched libration limit (theory.md 11.5, T 83a),
/// "NAME.current_off" where the libration's amplitude rises through its A_off and
/// "NAME.current_on" where it falls through A_on. A run's events are the scenario's and these,
/// after them.
std::vector<EventSpec> reelEvents(const Model& model);

/// Checks the events against the model (unique names, none a reel end's, an `after` that names
/// another event or a reel end, conditions on columns of its time series); throws SpecError
/// keyed "events[i]..." otherwise.
void validateEvents(const Model& model, const std::vector<EventSpec>& events);
/// What a run cannot do yet with a bead tether (theory.md 15.6): events that change the model.
/// SpecError at the key otherwise.
void validateBeadTethers(const Model& model, const SimulationSpec& sim);

/// The state at t within the step just taken (false if the dense output cannot give it).
using DenseState = std::function<bool(double t, const double*& y)>;

/// Where, in (lo, hi], `holds` becomes true (false at lo, true at hi): bisection on the dense
/// output to 1e-9 s and rounding; the first time found true (hi if the output fails).
double bisectCrossing(double lo, double hi,
                      const std::function<bool(double t, const double* y)>& holds,
                      const DenseState& dense);

class EventMonitor {
 public:
  using Dense = DenseState;

  /// events must have passed validateEvents; loads and control as the run's (a condition's
  /// quantity is the time series' value, evaluated with them). The reel events of `original` (the
  /// run's model at t = 0: reelEvents) follow them.
  EventMonitor(const Model& model, const std::vector<EventSpec>& events, const Model& original,
               const LoadFunction& loads, const ControlFunction& control);

  /// At the run's start t0: the events that fire there (a time of t0, a condition that holds
  /// in the direction it asks for), in order, up to the first that stops the run or changes
  /// its model (the run then calls changeModel and start again).
  std::vector<FiredEvent> start(double t0, const double* y0);
  /// After the step (t0, t1] with y1 at t1: the events that fire in it, in time order (a
  /// condition at its crossing to 1e-9 s), up to and with the first that stops the run or
  /// changes its model (the rest of the step is then not the run's).
  std::vector<FiredEvent> step(double t0, double t1, const double* y1, const Dense& dense);
  /// Every event's progress, and the restoring of it (a continuation, theory.md 7.2; refused
  /// with std::invalid_argument unless it names the same events in the same order).
  EventsProgress progress() const;
  /// The run goes on at (t, y) with `model` (an event's change, theory.md 7.3): the conditions
  /// are evaluated there with it. model must outlive the monitor or the next change.
  void changeModel(const Model& model, double t, const double* y);
  /// After a change at (t, y): the first latching reel that cannot stay stuck there (its slip,
  /// theory.md 5.6), fired; empty if none. The run changes the model again and asks again.
  std::vector<FiredEvent> slipsAt(double t, const double* y);
  void restore(const EventsProgress& p);

 private:
  struct Armed {
    const EventSpec* spec = nullptr;
    int column = -1;     // a condition's column in the output table
    int reel = -1;       // a reel event's tether: its quantity from the state (theory.md 5.5-5.6)
    bool armed = false;  // a time, a condition, or an `after` whose event fired
    bool done = false;   // fired, and once
    double at = 0.0;     // [s] when a time or an `after` fires
    double g = 0.0;      // a condition's quantity less its threshold at t_
  };
  double value(const Armed& a, double t, const double* y);  // quantity at (t, y)
  FiredEvent fire(Armed& a, double t, double value);
  void evaluateAll(double t, const double* y);  // every condition's g, and the angles' state
  /// Every condition's g at (t, y) (0 for the other events), the pitch continued from `state`,
  /// which then holds (t, y)'s.
  void conditionsAt(double t, const double* y, OutputState& state, std::vector<double>& g);

  /// Reel event i's tether in the model (its threshold or direction and the link its quantity
  /// is read from), armed as its reel's state says; inert where the tether has no controlled
  /// reel any more (a cut one).
  void placeReelEvent(size_t i);
  /// A reel event's quantity less its threshold at (t, y): the length from its end, the rate, or
  /// the holding force beyond what the stuck reel holds (an evaluation of the derivative).
  double reelValue(const Armed& a, double t, const double* y);

  std::vector<EventSpec> reel_events_;  // (owned: the last of events_ point into it)
  const Model* model_;
  OutputTable table_;
  Workspace ws_;
  VecX ydot_;  // (a slip's evaluation)
  std::vector<Armed> events_;
  std::vector<double> row_;
  OutputState state_;                 // at t_: the pitch columns continue from it
  double t_ = 0.0;                    // [s] where every condition's g holds
  std::vector<bool> fired_at_start_;  // what start() fired
  bool has_conditions_ = false;
};

}  // namespace tethys::detail
