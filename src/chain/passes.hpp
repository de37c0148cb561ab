// The per-link steps of the order-N pipeline (private to the library). The public stages of
// dynamics.hpp run each step over the whole chain; evaluateDerivative fuses them into one
// outward pass (kinematics, link terms, per-link solve, elimination of the joint at the root)
// and one inward pass (joint force, accelerations), so each link's data is touched while it is
// in cache. Each step of link k reads only link k and its parent k - 1 (outward) or link k + 1
// (inward).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"

namespace tethys::detail {

/// Time, profile side and the reference orbit at t (from the state's reference block, y), for
/// the steps below.
void beginEvaluation(const Model& model, Workspace& ws, double t, ProfileSide side,
                     const double* y);
/// The key of the reference orbit part `root`'s Encke deviation counts from (theory.md 11.6,
/// 7.4): for the first part the model's reference block (the model's orbit's initial state
/// without one), for a separated part its own block. reference_orbit.cpp.
ReferenceKey partReferenceKey(const Model& model, int root, const double* y);
/// Writes a key into a reference block (its offsets, if any, are left as they are).
void writeReferenceKey(const ReferenceLayout& R, const ReferenceKey& key, double* y);
/// The reference orbits at t = 0 (docs/theory.md 11.6): the model's orbit, written into the
/// state's reference blocks (initialState does it), the offsets 0.
void writeInitialReference(const Model& model, double* y);
/// The first part's reference Kepler orbit at t: model.orbit until a re-basing, then the orbit
/// of the state's reference block (cached in ws).
OrbitState referenceStateAt(const Model& model, WorkspaceData& ws, double t, const double* y);
/// Each separated part's reference at t (its LinkCache::part_reference), after ws.orbit_state.
void partReferencesAt(const Model& model, WorkspaceData& ws, double t, const double* y);
/// Part `root`'s reference orbit at the last evaluation relative to ws.orbit_state, position
/// [m] and velocity [m/s] (P axes): what its free root's D_rel adds to its deviation (for the
/// first part, minus a perturbed pinned link's deviation; 0 otherwise).
struct ReferenceOffset {
  Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
};
ReferenceOffset partReferenceOffset(const Model& model, const WorkspaceData& ws, int root);
/// [m] How far the centre of mass of part `root` (a perturbed pinned link's root for the first
/// part, theory.md 11.7) is from its reference orbit at (t, y) (0 with a pinned first link on
/// the Kepler orbit), which simulate re-bases beyond SimulationSpec::rebase_distance. Overwrites
/// ws. reference_orbit.cpp.
double referenceDeviation(const Model& model, Workspace& ws, double t, const double* y,
                          int root = 0);
void linkPositions(const Model& model, WorkspaceData& ws, int k, const double* y);
void linkVelocities(const Model& model, WorkspaceData& ws, int k, const double* y);
/// Calls the built-in reel laws and the control law, and applies their commands: a rate reel's
/// through its servo (theory.md 5.1), a tension reel's brake force clipped (5.2), if the model
/// has controlled reels (after all kinematics, before any link terms). actuators.cpp.
void applyControl(const Model& model, Workspace& ws);
/// The sampled reel laws whose sample time t is (t = k T, T 78b): each one's law run at (t, y),
/// its command written into y's held slice. True if any was sampled.
bool sampleReelLaws(const Model& model, Workspace& ws, double t, double* y);
/// The amplitude A [rad] of a tether's libration from its energy (T 83), in and out of plane
/// (the dumbbell's first integrals, T 27 and its roll), the larger; n the orbit's mean motion.
double librationAmplitude(const Libration& lib, double n);
/// Whether t is a sample time k T of a period T [s] (to rounding).
inline bool isSampleTime(double t, double T) {
  return std::abs(t - std::round(t / T) * T) <= 1e-9 * std::max(T, std::abs(t));
}
/// The periods [s] at which the model samples (its sampled reel laws', T 78b, and its on/off
/// thrusters', T 80a): each k T is a stop of the run. sampled_actuators.cpp.
std::vector<double> samplePeriods(const Model& model);
/// The on/off thrusters whose sample time t is (T 80a): the control pass at (t, y) (the
/// schedules, then the control law) gives each its command, whose pulse from t it writes into
/// y's pulse_end slice. True if any was sampled.
bool sampleThrusters(const Model& model, Workspace& ws, double t, double* y);
/// The ends of the pulses in y after t [s], in no order (the run's stops until they pass).
void pulseEndsAfter(const Model& model, double t, const double* y, std::vector<double>& out);
/// The lagging reel actuators' states at the start of a run (T 78c): each the command of its
/// built-in law (or its held command, or without a law the default command) at (t, y), within
/// its range, as an actuator at rest with its command.
void startActuatorLags(const Model& model, Workspace& ws, double t, double* y);
/// The chain's response to a unit lddot of the tension reel of tether j (its h changes by its
/// extra right-hand side, the joint at its tip by T i), from the factors of the last solve:
/// into column `column` of every link's vdot_response and lambda_response.
void chainResponse(const Model& model, WorkspaceData& ws, int j, int column);
/// After a chain solve with every tension reel at lddot = 0: the reels' lddot from their l
/// equations (T 23) and the chain's accelerations and joint forces with them (theory.md 5.2).
void solveTensionReels(const Model& model, Workspace& ws);
/// Calls the user's load function, if any (after all kinematics, before any link terms).
void applyLoadFunction(const Model& model, Workspace& ws);
void linkTerms(const Model& model, WorkspaceData& ws, int k);

/// Link sizes whose per-link solve has compile-time dimensions (chain_solve.cpp): rigid bodies
/// (6) and tethers with 1, 2 or 3 modes in every direction (8, 11, 14).
constexpr bool hasFixedSizeSolver(int nv) {
  return nv == 6 || nv == 8 || nv == 11 || nv == 14;
}

/// Outward step of the joint-force solve: link k's solve (T 14a-b: its factor and the products
/// A M^-1 A^T, A M^-1 B^T, B M^-1 B^T, A M^-1 h, B M^-1 h), then the elimination of joint k (at
/// link k's root) from the block-tridiagonal system (eq. 51).
/// Returns false if a factor is not positive definite.
bool eliminateJoint(const Model& model, WorkspaceData& ws, int k);
/// Link k's part of the solve for a new h (c.h) with the factor of the last eliminateJoint: h's
/// column of c.forward, c.Au and c.Bu (T 14b). Then eliminateJointRhs, for every link in turn,
/// and substituteJoint solve the chain with the same matrices and the new right-hand sides.
void solveLinkForce(LinkCache& c);
/// The right-hand side part of eliminateJoint alone: joint k's eliminated right-hand side from
/// link k's c.Au, c.Bu and joint k - 1's, with the factors of the last eliminateJoint.
void eliminateJointRhs(const Model& model, WorkspaceData& ws, int k);
/// Inward step: joint force lambda_k (given lambda_{k+1}), then link k's accelerations.
/// definite = every eliminateJoint returned true (otherwise the results are NaN).
void substituteJoint(const Model& model, WorkspaceData& ws, int k, bool definite);

}  // namespace tethys::detail
