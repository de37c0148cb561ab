// Where a run stands at its end, to continue it as if it had never stopped (docs/theory.md 7.2):
// the state at the end time, and the integration that was under way there, from the start of
// the step that reached the end. A continuation takes that step again and goes on; with the
// explicit methods its outputs equal those of the unsplit run to the bit.
#pragma once

#include <string>
#include <vector>

#include "tethys/events.hpp"
#include "tethys/outputs.hpp"
#include "tethys/types.hpp"

namespace tethys {

/// The angles' continuity through a series of rows (T 68): the last row's time and angles.
struct AngleHistory {
  double t = 0.0;                  // [s]
  std::vector<LinkAngles> angles;  // per link (empty: no row yet)
};
AngleHistory angleHistory(const OutputState& state);
/// An OutputState that continues the angles from `history` (OutputTable::row's `state`).
OutputState continuedFrom(const AngleHistory& history);

/// One event's progress (theory.md 7.1), by name.
struct EventProgress {
  std::string name;
  bool armed = false;  // a time, a condition, or an `after` whose event fired
  bool done = false;   // fired, and once
  double at = 0.0;     // [s] when a time or an `after` fires
  double g = 0.0;      // a condition's quantity less its threshold at EventsProgress::t
};
struct EventsProgress {
  double t = 0.0;  // [s] where every condition's g was evaluated
  std::vector<EventProgress> events;
  AngleHistory angles;  // the conditions' own pitch continuity
};

/// What `integrator: auto` has seen of the explicit steps (theory.md 14.5).
struct StiffnessProgress {
  std::vector<double> steps;  // [s] the last steps, a ring
  long count = 0;             // accepted steps seen
  double omega_max = 0.0;     // [rad/s] at the last check
  double held = 0.0;          // [-] h omega_max of the median step there
};

struct RunCheckpoint {
  double t = 0.0;  // [s] the time the run reached (its end time, its last output)
  VecX y;          // the state there (after any velocity jump at t)
  /// The run loop before the step that reached t: the state (t_step, y_step), the step it
  /// attempts next [s] (0: ARKODE's estimate), the explicit controller's error history (T 70),
  /// whether that step is the first since the integrator (re)started, and the method in use.
  double t_step = 0.0, h_step = 0.0;
  VecX y_step;
  double step_error = 1.0;
  bool first_step = true;
  bool implicit = false;
  double implicit_from = -1.0;  // [s] `auto`: when the implicit method took over (< 0: not)
  std::string implicit_reason;
  long next_output = 1;  // the next output is next_output * output_interval
  long steps_taken = 0;  // accepted steps, against max_steps
  double next_rebase_check = 0.0, next_reentry_check = 0.0;  // [s]
  EventsProgress events;
  StiffnessProgress stiffness;
  std::vector<AppliedAction> changes;  // the model's changes up to t_step, in order
};

}  // namespace tethys
