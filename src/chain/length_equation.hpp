// The l equation of a tether (T 15, private to the library): its f_l after an evaluation, and
// its response to the accelerations.
#pragma once

#include "chain/workspace.hpp"

namespace tethys::detail {

/// f_l of tether k's l equation (T 15), after evaluateDerivative; outputs carry it as
/// TetherOutputs::length_force.
double lengthForce(const Model& model, const Workspace& ws, int k);
/// The change of tension reel k's f_l (T 15) when its link accelerations change by dvdot (nv
/// entries), the joint force at its tip by dlambda_tip [N] and its lddot by dlddot [m/s^2]:
/// the part of f_l linear in the accelerations (T 32, allocation free). It takes the reel's h per
/// unit lddot (extra_rhs) and the s field of tetherLengthColumn from the link terms of the same
/// evaluation.
double lengthForceResponse(const Model& model, const Workspace& ws, int k, const double* dvdot,
                           const Vec3& dlambda_tip, double dlddot);
/// lengthForce with the s field and its Gram product already in the tether's length
/// scratch (from tetherLengthColumn or lengthForce in the same evaluation).
double lengthForceOnLengthField(const Model& model, const Workspace& ws, int k);

}  // namespace tethys::detail
