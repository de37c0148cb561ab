// Energies and momenta of the whole system (after computePositions and computeVelocities).
#pragma once

#include <cmath>

#include "tethys/dynamics.hpp"

namespace tethys {

struct Invariants {
  double kinetic = 0.0;      // [J]
  double gravity = 0.0;      // [J] eq. (17)
  double strain = 0.0;       // [J] eq. (19)
  double dissipation = 0.0;  // [W] Rayleigh function W of eq. (20)
  double energy() const { return kinetic + gravity + strain; }
  Vec3 momentum = Vec3::Zero();          // [kg m/s] P frame
  Vec3 angular_momentum = Vec3::Zero();  // [kg m^2/s] about Earth's centre, P frame
  double mass = 0.0;                     // [kg]
  /// E - m eps_ref and H - m h_ref, with eps_ref = v^2/2 - mu/r and h_ref = r x v of the reference
  /// Kepler orbit (constants of it): the same information as E and H, computed from positions
  /// and velocities relative to the reference orbit, so they keep their digits (E itself is
  /// 2.7e12 J for the station and known only to ~3e-3 J). Use them to measure drift.
  double energy_deviation = 0.0;                   // [J]
  Vec3 angular_momentum_deviation = Vec3::Zero();  // [kg m^2/s]
  Vec3 r_cm = Vec3::Zero(), v_cm = Vec3::Zero();   // [m], [m/s] P frame
  /// [m] r_cm less the reference orbit's position, P axes, to full precision (not r_cm - r_ref).
  Vec3 r_cm_rel = Vec3::Zero();
  /// Energy and angular momentum of the motion relative to the centre of mass: E less the
  /// centre of mass's orbital energy M (v_cm^2 / 2 - mu / r_cm + phi_J(r_cm)) (T 33).
  double energy_relative = 0.0;                   // [J]
  Vec3 angular_momentum_relative = Vec3::Zero();  // [kg m^2/s]
  double kinetic_relative = 0.0;  // [J] kinetic energy of the motion relative to the centre of mass
};

/// A scale for energy drift that is never near zero where anything moves: K_rel + |E_rel - K_rel|
/// from the relative kinetic and total energies (E_rel itself can cancel, e.g. a lone body
/// turning once per orbit; docs/theory.md section 8).
inline double energyScale(double kinetic_relative, double energy_relative) {
  return kinetic_relative + std::abs(energy_relative - kinetic_relative);
}

Invariants computeInvariants(const Model& model, const Workspace& ws);
/// The same of one part of the system (theory.md 7.4): the links from the root `root` to the
/// next root. The parts' masses, momenta, energies and their deviations add up to the whole's.
Invariants partInvariants(const Model& model, const Workspace& ws, int root);

/// Which energy statement a run can be checked against (docs/theory.md section 8).
enum class EnergyCheck {
  kEnergy,         // free first link, nothing prescribed moves, no damping: E conserved
  kJacobi,         // first link pinned to a circular orbit, otherwise as above: E - n H_z
  kEnergyBalance,  // free, with reels, offset drives or damping: E - int (P - 2 W) dt
  kJacobiBalance,  // pinned circular, with them: (E - n H_z) - int (P - 2 W) dt
  kNone,           // first link pinned to an elliptic orbit: the orbit does work on the system
};
EnergyCheck energyCheck(const Model& model);
/// The check is of the Jacobi integral E - n H_z (a pinned first link), not of E.
inline bool checksJacobi(EnergyCheck c) {
  return c == EnergyCheck::kJacobi || c == EnergyCheck::kJacobiBalance;
}
/// What the check measures, in words (summary.json).
const char* describe(EnergyCheck check);

/// Which part of the angular momentum about Earth's centre a run conserves (docs/theory.md 8).
enum class AngularMomentumCheck {
  kFull,   // free first link, point-mass gravity, no drag or Lorentz force: H
  kAxial,  // free, with the zonal harmonics (axisymmetric about the pole): H . pole
  kNone,   // pinned (the orbit exerts a torque), or drag or the Lorentz force act
};
AngularMomentumCheck angularMomentumCheck(const Model& model);
const char* describe(AngularMomentumCheck check);

}  // namespace tethys
