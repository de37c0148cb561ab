// The environment's forces on one link (private to the library; docs/theory.md 11.3): each
// function adds the link's generalized forces to its h and returns what the l equation, the
// invariants and the outputs need of them. The one place an environment force enters a link.
#pragma once

#include <array>

#include "mechanics/link_state.hpp"
#include "tethys/environment.hpp"
#include "tethys/limits.hpp"
#include "tethys/model.hpp"

namespace tethys::detail {

struct LinkEnvironment {
  double potential = 0.0;     // [J] of the conservative forces (the zonal harmonics, T 33)
  double length_force = 0.0;  // [N] a tether's part of f_l (T 15): rho phi_J(root) - Q_l (T 36)
  double power = 0.0;         // [W] of the forces that are not conservative (drag)
  Vec3 force = Vec3::Zero();  // [N] their resultant, P axes (a perturbed pinned orbit's, T 63)
  /// [J/kg] a deployer's: d(m phi_J(c))/dm for mass leaving at the stow point, c the centre of
  /// mass (the deploying tether's f_l gains -rho times it, T 36).
  double stow_potential = 0.0;
  // A tether that carries a current (theory.md 11.5, T 44-T 46; a bare one's, 11.9):
  double current = 0.0;            // [A] root to tip (a bare tether's: its mean int I dx / l)
  double contactor_current = 0.0;  // [A] a bare tether's contactor emits (T 89)
  double bias_root = 0.0, bias_tip = 0.0;  // [V] a bare tether's bias to the plasma at its ends
  double saturated_length = 0.0;           // [m] its stretch at zero bias (T 89a)
  double emf = 0.0;                        // [V] int (Rdot - v_plasma) x B . dR, root to tip
  Vec3 lorentz_force = Vec3::Zero();       // [N] int I dR x B, P axes
  double lorentz_power = 0.0;              // [W] its power (part of `power`)
};

/// An environment node of a tether (T 4, eq. 8; body axes): g = l xi i + Phi delta, the slope
/// Phi' delta, dR/dl at the material point s, R from the Earth's centre, and (if computed with
/// its velocity) Rdot and the tangent dR/dx (unnormalized).
struct TetherNode {
  Vec3 g, slope, s, R, Rdot, dRdx;
};

/// A tether's magnetic field and motional EMF (T 44, T 45), functions of its positions and
/// velocities alone: the velocity pass computes them, so that a current law sees the EMF before
/// the forces are formed from them (which take the nodes from here).
struct TetherField {
  std::array<TetherNode, limits::kMaxEnvironmentNodes> nodes;  // with their velocities
  std::array<Vec3, limits::kMaxEnvironmentNodes> node_B;  // [T] at each environment node, body axes
  double emf = 0.0;                                       // [V] T 45, root to tip
  Vec3 mean_B_P = Vec3::Zero();                           // [T] (1/l) int B dx, P axes
};
/// (Written into `out`, the first numEnvironmentNodes() nodes: a field holds room for the most.)
void tetherField(const EnvironmentModel& env, const EnvironmentInstant& now, const TetherModel& tm,
                 const LinkKinematics& kin, const TetherCache& tc, TetherField& out);

/// A rigid link: the zonal acceleration at its centre of mass (T 33), as a force on the origin
/// (P) and its torque about it (body axes).
LinkEnvironment rigidEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                 const RigidModel& rm, const LinkKinematics& kin, LinkTerms& out);
/// A tether: the force per unit length along it at the environment nodes (T 35), projected on
/// (Ddot, alphadot, betadot, deltadot); with a current (field: its tetherField, or null), the
/// Lorentz force (T 44) under tc.current_command, the ohmic law or a bare tether's profile.
LinkEnvironment tetherEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                  const TetherModel& tm, const LinkKinematics& kin,
                                  const TetherCache& tc, const TetherField* field, LinkTerms& out);

/// A bead tether (theory.md 15, T 94a): the zonal gravity at each of its points (the exit and the
/// beads, P axes) and the drag of the normal wind on each segment at its midpoint, half to each
/// of its points, into out.h.
LinkEnvironment beadEnvironment(const EnvironmentModel& env, const EnvironmentInstant& now,
                                const TetherModel& tm, const LinkKinematics& kin,
                                const BeadCache& bc, LinkTerms& out);

}  // namespace tethys::detail
