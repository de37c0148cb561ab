// Test-only reference: the assembled coupled system M = J^T M_t J, F = J^T (h - M_t c)
// (paper eqs. 44-46 with J = R^v), solved densely. Never used in the production path.
#pragma once

#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"

namespace tethys::testing {

struct DenseSystem {
  MatX J;   // d v_t / d v: stacked link velocities from the free velocities
  VecX c;   // acceleration bias of the stacked link velocities
  MatX Mt;  // block-diagonal decoupled mass matrix
  VecX ht;  // stacked h
  MatX M;   // coupled mass matrix J^T M_t J (nvel x nvel)
  VecX F;   // J^T (h - M_t c)
};

/// Requires computeLinkTerms to have run on ws.
DenseSystem assembleDense(const Model& model, const Workspace& ws);
/// The order-N solve's link accelerations (each link's vdot of the last evaluation), stacked as
/// denseLinkAccelerations stacks them.
VecX stackedLinkAccelerations(const Model& model, const Workspace& ws);
/// Stacked link accelerations v_t' from the dense solve.
VecX denseLinkAccelerations(const Model& model, const Workspace& ws);

/// The dense solve with the tension reels' lengths as coordinates (docs/theory.md 5.2): the
/// unknowns are (q'', lddot of each reel in ws.data().tension_reels), the link accelerations are
/// v_t' = J q'' + G lddot + c (G: the unit tip acceleration T i of each reel carried down the
/// chain), the link forces h_t + E lddot (E: each reel's h per unit lddot), and each reel's row is
/// its l equation T 23 with f_l taken from lengthForce (T 15) at unit accelerations (it is affine
/// in them). Requires computeLinkTerms to have run on ws (every tension reel at lddot = 0); ws
/// is modified (accelerations and joint forces overwritten).
struct DenseReelSolution {
  VecX link_accelerations;  // stacked v_t'
  VecX reel_accelerations;  // lddot per tension reel [m/s^2]
  double asymmetry = 0.0;   // max |A - A^T| / max |A| of the augmented mass matrix
};
DenseReelSolution denseReelSolve(const Model& model, Workspace& ws);

}  // namespace tethys::testing
