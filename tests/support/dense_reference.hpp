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
/// Stacked link accelerations v_t' from the dense solve.
VecX denseLinkAccelerations(const Model& model, const Workspace& ws);

}  // namespace tethys::testing
