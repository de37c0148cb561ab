// Events of a run (docs/scenario.md "Events", docs/theory.md 7.1): a trigger (a time, a
// quantity of the time series crossing a threshold, or another event and a delay) and the
// actions it takes when it fires.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tethys/types.hpp"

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

/// A value a `set` action gives (docs/scenario.md "Events"): a number in the key's unit, a
/// vector (an attachment's offset [m]) or a named choice (a law's type).
struct ParameterValue {
  enum class Kind { kNumber, kVector, kChoice };
  Kind kind = Kind::kNumber;
  double number = 0.0;
  Vec3 vector = Vec3::Zero();
  std::string choice;
};

/// One assignment of a `set`: the key, as the scenario spells it below the link (e.g.
/// "tether.reel.max_rate_m_s"), of the link named `link`.
struct ParameterAssignment {
  std::string link;
  std::string key;
  ParameterValue value;
  /// The scenario's path of the key, as `--set` writes it: "links.LINK.KEY".
  std::string path() const { return "links." + link + "." + key; }
  /// link and key from such a path; false (and nothing set) if it is not one.
  bool setPath(const std::string& path);
};

enum class ActionKind {
  kStop,     // end the run there, as completed
  kLock,     // the tether's reel holds its length (an impulsive stop if it moves; theory.md 7.3)
  kUnlock,   // the reel lets it go again
  kSet,      // values that may change during a run take new ones (theory.md 7.3)
  kRelease,  // the body at a tether's tip separates and flies on free (theory.md 7.4)
  kCut,      // the tether is severed at a material point (theory.md 7.4)
  // A latching reel's own (theory.md 5.6; the run's, not a scenario's):
  kStick,  // its rate passed zero: its static friction holds it (a lock that may slip)
  kSlip,   // the force that holds it exceeded what it can hold: it moves `direction`'s way
  // A switched libration limit's own (theory.md 11.5, T 83a):
  kCurrentOff,  // the tether's libration rose through A_off: its current goes off
  kCurrentOn,   // it fell through A_on: its current comes back
};

struct EventAction {
  ActionKind kind = ActionKind::kStop;
  std::string link;                      // kLock, kUnlock, kCut: the tether; kRelease: the body
  std::vector<ParameterAssignment> set;  // kSet, applied together
  double at_xi = 0.0;  // kCut: where along the tether, 0 at its root, 1 at its tip
  /// [m] kCut within a tether (0 < at_xi < 1): its length l when the run cut it, which sets the
  /// pieces' lengths at_xi l and (1 - at_xi) l. The run fills it in the actions it applied (a
  /// continuation replays them: theory.md 7.2); 0 in a scenario's events.
  double length_at_cut = 0.0;
  /// [m] kLock by a reel's end stop (docs/theory.md 5.5): the end it holds the length at (the
  /// crossing is located to 1e-9 s; the length is put there exactly). 0: where it is.
  double hold_length = 0.0;
  /// kSlip: +1 the reel slips paying out, -1 reeling in.
  int direction = 0;
  static EventAction stop() { return {}; }
  static EventAction lock(std::string tether) { return {ActionKind::kLock, std::move(tether), {}}; }
  static EventAction unlock(std::string tether) {
    return {ActionKind::kUnlock, std::move(tether), {}};
  }
  static EventAction assign(std::vector<ParameterAssignment> set) {
    return {ActionKind::kSet, {}, std::move(set)};
  }
  static EventAction release(std::string body) {
    return {ActionKind::kRelease, std::move(body), {}};
  }
  static EventAction cut(std::string tether, double at_xi) {
    return {ActionKind::kCut, std::move(tether), {}, at_xi};
  }
  static EventAction stick(std::string tether) {
    return {ActionKind::kStick, std::move(tether), {}};
  }
  static EventAction currentOff(std::string tether) {
    return {ActionKind::kCurrentOff, std::move(tether), {}};
  }
  static EventAction currentOn(std::string tether) {
    return {ActionKind::kCurrentOn, std::move(tether), {}};
  }
  static EventAction slip(std::string tether, int direction) {
    EventAction a{ActionKind::kSlip, std::move(tether), {}};
    a.direction = direction;
    return a;
  }
  /// It changes the model the run goes on with (lock, unlock, set, release, cut).
  bool changesModel() const { return kind != ActionKind::kStop; }
  /// It splits the system into one more part (release, cut: theory.md 7.4).
  bool separates() const { return kind == ActionKind::kRelease || kind == ActionKind::kCut; }
  /// A switched libration limit's own: its current goes off or on (T 83a).
  bool switchesCurrent() const {
    return kind == ActionKind::kCurrentOff || kind == ActionKind::kCurrentOn;
  }
  /// A cut within a tether (0 < at_xi < 1), which makes a new link of its tip side (7.4).
  bool cutsWithin() const { return kind == ActionKind::kCut && at_xi > 0.0 && at_xi < 1.0; }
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
  /// [J] The change of the system's energy by its actions (an impulsive stop or start of a
  /// reel, theory.md 7.3); 0 for the others.
  double energy_change = 0.0;
  /// [kg m^2/s] The change of the angular momentum about Earth's centre by its actions, P axes:
  /// the fit of the pieces' shapes at a cut within a tether (theory.md 7.4, T 73); 0 for the
  /// others, which keep it.
  Vec3 angular_momentum_change = Vec3::Zero();
  /// An action changed the model: the run restarted there from the changed one.
  bool changed_model = false;
  /// After a release (theory.md 7.4): every part of the system, by its root link, and the
  /// osculating orbit of its centre of mass just after (the point mass's, P frame).
  struct PartOrbit {
    std::string root;
    double mass = 0.0;                    // [kg]
    double perigee_radius = 0.0;          // [m]
    double apogee_radius = 0.0;           // [m] (NaN on an open orbit)
    double period = 0.0;                  // [s] (NaN on an open orbit)
    Vec3 velocity_change = Vec3::Zero();  // [m/s] v_cm less the whole's, P axes
  };
  std::vector<PartOrbit> parts;
};

/// An action that changed the model (theory.md 7.3), and when: a continuation replays them on
/// the scenario's model to go on with the same one.
struct AppliedAction {
  double t = 0.0;  // [s]
  EventAction action;
};

/// An action's name in files: "stop", "lock", "unlock", "set", "release", "cut", "stick",
/// "slip".
const char* actionName(ActionKind a);

}  // namespace tethys
