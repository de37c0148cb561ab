// The compiler's steps and the one reading of a link's length and attachment (private to the
// library; compile() and initialState() in tethys/model.hpp are the public entry points).
#pragma once

#include <string>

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

/// The link a separating action (a release or a cut, theory.md 7.4) frees: the body it
/// releases, the body at the tip of a tether cut at 1, the tether cut at 0 (its root); -1 with
/// the reason in `problem` when there is none (no such link, a release of a tether, a cut of a
/// body, a tether's tip that holds no body, a cut within the tether: not yet).
int separatedLink(const Model& model, const EventAction& action, std::string& problem);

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
};
MassesAround massesAround(const Model& model, int k);

}  // namespace tethys
