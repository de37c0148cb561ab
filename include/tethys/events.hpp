// Events of a run (docs/scenario.md "Events", docs/theory.md 7.1): a trigger (a time, a
// quantity of the time series crossing a threshold, or another event and a delay) and the
// actions it takes when it fires.
#pragma once

#include <string>
#include <vector>

namespace tethys {

enum class EventTrigger {
  kTime,       // t reaches time
  kCondition,  // a time-series column crosses threshold in `crossing`'s direction
  kAfter,      // delay after the event `after` fired
};

/// Which way a condition's quantity must cross its threshold. kAtLeast and kAbove fire upward
/// (also at t = 0 if they hold there), kAtMost and kBelow downward; kUpward and kDownward are
/// "crosses ... upward/downward" and never fire at t = 0.
enum class Crossing { kAtLeast, kAbove, kAtMost, kBelow, kUpward, kDownward };

/// A condition: `quantity op threshold` or `quantity crosses threshold upward|downward`.
struct EventCondition {
  std::string quantity;  // a time-series column (docs/scenario.md, "Outputs")
  Crossing crossing = Crossing::kAtLeast;
  double threshold = 0.0;  // in the column's unit
};

/// The text of a condition, read: "tether.length_m >= 19800", "cm_altitude_m < 200000",
/// "sub.pitch_deg crosses 0 upward". Throws EventConditionError with the offset of the part
/// that is wrong.
EventCondition parseEventCondition(const std::string& text);
struct EventConditionError {
  std::string message;
  size_t offset = 0;  // [characters] into the text
};

enum class EventAction {
  kStop,  // end the run there, as completed
};

struct EventSpec {
  std::string name;  // unique among the run's events
  EventTrigger trigger = EventTrigger::kTime;
  double time = 0.0;  // [s] kTime
  EventCondition condition;
  std::string after;   // kAfter: the event whose firing starts the delay
  double delay = 0.0;  // [s] kAfter (>= 0)
  bool once = true;    // false: a condition fires at every crossing
  std::vector<EventAction> actions;
};

/// One firing: the event, when, and the value of what triggered it (the quantity's for a
/// condition, t for the others).
struct FiredEvent {
  std::string name;
  double time = 0.0;   // [s]
  double value = 0.0;  // the condition's quantity at `time` (its unit), or time [s]
  bool stopped = false;
  std::vector<EventAction> actions;  // what it did, in order
};

const char* actionName(EventAction a);

}  // namespace tethys
