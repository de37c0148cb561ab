// The l equation's response to the accelerations (private to the library; the equation itself
// is tethys::lengthForce, T 15, in length_equation.cpp).
#pragma once

#include "workspace.hpp"

namespace tethys::detail {

/// The change of tension reel k's f_l (T 15) when its link accelerations change by dvdot (nv
/// entries), the joint force at its tip by dlambda_tip [N] and its lddot by dlddot [m/s^2]:
/// the part of f_l linear in the accelerations (T 32, allocation free). It takes the reel's h per
/// unit lddot (extra_rhs) and the s field of tetherLengthColumn from the link terms of the same
/// evaluation.
double lengthForceResponse(const Model& model, const Workspace& ws, int k, const double* dvdot,
                           const Vec3& dlambda_tip, double dlddot);
/// tethys::lengthForce with the s field and its Gram product already in the tether's length
/// scratch (from tetherLengthColumn or lengthForce in the same evaluation).
double lengthForceOnLengthField(const Model& model, const Workspace& ws, int k);

}  // namespace tethys::detail
