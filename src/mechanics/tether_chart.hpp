// A tether's chart (docs/theory.md 3.6): the constant rotation C that its pitch and roll count
// from, T = C Rz(alpha) Ry(beta) (T 64), and the exact change to a new chart before the angles
// near their singularity at roll +-90 deg (T 65-T 66). Functions of one link's state.
#pragma once

#include "tethys/model.hpp"

namespace tethys::detail {

/// |roll| in a chart beyond which the tether moves to a new one (60 deg: the angles' Jacobian E
/// keeps cos(beta) >= 1/2 and every chart serves at least 60 deg of the tether's turning).
constexpr double kChartRollLimit = 60.0 * kPi / 180.0;

/// Rz(alpha) Ry(beta) from the sines and cosines of pitch and roll: a tether frame in its chart
/// (T 64; the one place the matrix is written).
inline Mat3 pitchRollFrame(double sa, double ca, double sb, double cb) {
  Mat3 T;
  T << ca * cb, -sa, ca * sb, sa * cb, ca, sa * sb, -sb, 0.0, cb;
  return T;
}

/// C from the chart's rotation vector c (axis times angle [rad], P axes; c = 0 is P itself).
Mat3 chartRotation(const double* c);

/// Whether tether link `lm`'s roll in the state y is beyond kChartRollLimit.
bool chartNearSingularity(const LinkModel& lm, const double* y);

/// Moves tether link `lm` of the state y to the chart of its present frame (T 65-T 66): the new
/// chart is T, the angles become 0, their rates and the transverse modal rates are remapped so
/// that every material point keeps its position and velocity. Exact when the tether has as many
/// out-of-plane as in-plane modes; otherwise the spin's share of the unpaired modes' velocity
/// is dropped (theory.md 3.6), and the returned number is that kinetic energy per unit of the
/// tether's mass [J/kg] (0 when exact).
double switchTetherChart(const LinkModel& lm, double* y);

}  // namespace tethys::detail
