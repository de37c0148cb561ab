// The compiler's steps and the one reading of a link's length and attachment (private to the
// library; compile() and initialState() in tethys/model.hpp are the public entry points).
#pragma once

#include <string>
#include <vector>

#include "tethys/events.hpp"
#include "tethys/model.hpp"

namespace tethys {

/// Which checks apply: a spec at a run's start, or the spec a `set` makes of a later phase of
/// it (theory.md 7.3), where what holds only at t = 0 (a reel's initial rate within its largest,
/// its shortest length at most l(0)) is not asked.
enum class SpecPhase { kStart, kLater };

/// The validation compile() starts with (throws tethys::SpecError).
void validateSpec(const SystemSpec& spec, SpecPhase phase = SpecPhase::kStart);

/// compile() for a later phase of a run (SpecPhase::kLater).
Model compileLaterPhase(const SystemSpec& spec);

/// Assigns every link's slices of the state (theory.md 4.1) and the model's sizes; compile()
/// calls it once the links are built.
void layOutState(Model& model);

/// The model after a release or a cut at t (theory.md 7.4): the body released, or the tether cut
/// at its root (its length held), or the body at its tip cut away, flies free with what hangs
/// below it; a cut within a tether (0 < at_xi < 1) splits it in two, the tip side a new link
/// (cutPieceName) inserted after it, each piece of constant length without reel or current
/// (action.length_at_cut, or where it is 0 the length at t without a state). The action is
/// added to the model's separations. Throws SpecError keyed by the action's name when it does
/// not apply (no such link, a release of a tether, a cut of a body, a tip that holds no body, a
/// tether cut already, a piece's name taken).
Model separatedModel(const Model& model, const EventAction& action, double t);

/// The name of the link a cut within `tether` makes of its tip side.
std::string cutPieceName(const std::string& tether);
/// The tether was cut (or is the piece of one cut within): its length stays.
bool wasCut(const Model& model, const std::string& tether);
/// A lock holds a tether's length from t on (a prescribed one paused, a reel locked), an
/// unlock lets it go (theory.md 7.3).
void holdTetherLength(TetherModel& tether, bool lock, double t);

/// A link a run may come to have (theory.md 7.4): as the model has it at t = 0, or a piece as
/// the cut that makes it would; whether it is a root once every separation is done.
struct PlannedLink {
  LinkModel link;
  bool root = false;
};
/// The links a run of `model` with these events may have, in the order it would have them: the
/// model's, with the piece of each cut within a tether after that tether (an action the model
/// refuses is left out: the events' check refuses it before a run).
std::vector<PlannedLink> plannedLinks(const Model& model, const std::vector<EventSpec>& events);
/// For each name, the index of the model's link of that name, or -1.
std::vector<int> linkIndices(const Model& model, const std::vector<std::string>& names);

namespace detail {
/// Link k flies free from now on with what hangs below it: it becomes a root (its position and
/// velocity become states: theory.md 1). A body (a release) leaves the tether above it with a
/// free end; a tether (cut at its root) leaves its deployer, whose stowed rest stays on it (the
/// tether's length must be held: a cut locks it first), and its attachment's drive. The state's
/// layout is laid out again. Throws SpecError (key "release") if k hangs from nothing.
void freeLink(Model& model, int k);
}  // namespace detail

/// A tether's length, rate and acceleration at t: its profile (prescribed, one-sided at a
/// breakpoint as `side` says), or for a controlled reel its states l and ldot in y
/// (the acceleration, which the control law sets, is then 0 here). The one place a length is read.
ProfileSample tetherLength(const LinkModel& tether, double t, const double* y,
                           ProfileSide side = ProfileSide::kAfter);
/// Link k's attachment on its parent at t (eq. 26 d_k and two derivatives, parent's body axes):
/// its profile, or for a controlled offset its states d and ddot in y (the acceleration, which
/// the servo sets, is then 0 here). The one place an attachment is read.
void attachmentAt(const LinkModel& link, double t, const double* y, ProfileSide side, Vec3& d,
                  Vec3& ddot, Vec3& dddot);

/// First longitudinal natural frequency used in the Rayleigh damping of eq. (20) [rad/s]:
/// a spring EA/l between a fixed root and the tip mass plus one third of the tether mass
/// (Rayleigh-Ritz with the linear mode U_1 = xi); pi/2 sqrt(EA/rho)/l for a free end.
double tetherDampingFrequency(const TetherModel& tether, double length);

/// The initial masses of the chain on either side of link k [kg]: the links before it, and
/// those after it.
struct MassesAround {
  double above = 0.0, below = 0.0;
  /// [kg] What link k's tether pulls against: the reduced mass above * below / (above +
  /// below), or with a pinned first link the chain below it alone (T 69).
  double reduced(bool pinned) const { return pinned ? below : above * below / (above + below); }
};
MassesAround massesAround(const Model& model, int k);

}  // namespace tethys
