// A bead tether's physics (private to the library; docs/theory.md 15): point masses on the
// tether's material points joined by tension-only axial springs with damping, the first spring
// from the exit at the link's origin D, the last bead at the tip.
#pragma once

#include <vector>

#include "tethys/model.hpp"
#include "tethys/types.hpp"

namespace tethys::detail {

/// The lumped masses of a tether of N beads and length l (T 91): rho L / 2 at the exit (index
/// 0, it moves with D), rho L at the inner beads and rho L / 2 at the last, L = l / N.
struct BeadMasses {
  double segment_length = 0;             // [m] L, every segment's unstretched length
  double exit = 0, inner = 0, last = 0;  // [kg]
  /// [kg] The mass of point j (0 the exit, 1..N the beads).
  double of(int j, int n) const { return j == 0 ? exit : j == n ? last : inner; }
};
BeadMasses beadMasses(const TetherModel& tm, double l);

/// The segments' state from the beads' positions and velocities relative to the exit (s_j =
/// r_j - D [m], w_j = u_j - Ddot [m/s], 3 x N, P axes): each one's strain, strain rate [1/s],
/// tension [N] (T 93) and unit direction (from point j - 1 to j).
struct BeadSegments {
  VecX strain, strain_rate, tension;  // N
  Mat3X direction;                    // 3 x N
};
void beadSegments(const TetherModel& tm, double l, const Mat3X& offset, const Mat3X& rel_velocity,
                  BeadSegments& out);

/// The segments' elastic Jacobians (T 98): each taut segment's stiffness d(tau e)/d d =
/// EA / L e e^T + EA eps / |d| (I - e e^T) and damping d(tau e)/d ddot = c_d / L e e^T, both
/// 0 where it is slack (eps <= 0), as the assumed modes' T 58 keeps the curvature term only
/// where eps > 0. 3 x 3 per segment, into stiffness[j] and damping[j] (sized N).
void beadSegmentJacobians(const TetherModel& tm, double l, const BeadSegments& s,
                          std::vector<Mat3>& stiffness, std::vector<Mat3>& damping);

/// [J] Strain energy sum EA L / 2 max(eps_j, 0)^2 and [W] the Rayleigh function W = sum c_d L / 2
/// epsdot_j^2 over taut segments (T 93) of a tether of length l.
double beadStrainEnergy(const TetherModel& tm, double l, const BeadSegments& s);
double beadDissipation(const TetherModel& tm, double l, const BeadSegments& s);

/// The point of a bead tether at the unstretched fraction xi of its length, linear between its
/// points (the exit, then the beads at s_j, 3 x N): relative to the exit [m], P axes.
Vec3 beadPointAt(const Mat3X& offset, double xi);
/// A bead tether's line, the chord from the exit to its tip (at `tip` from the exit, P axes):
/// the frame with x along it and y = z_P x x (T 1's at zero roll; P's y on the pole), and the
/// rate of its unit direction for the tip's velocity relative to the exit [1/s].
Mat3 beadChordFrame(const Vec3& tip);
Vec3 beadChordRate(const Vec3& tip, const Vec3& tip_velocity);
/// The index j of the segment (0-based, from the exit) that holds the fraction xi.
int beadSegmentAt(int beads, double xi);

}  // namespace tethys::detail
