// Coordinates z relative to the local orbital frame L of the reference orbit (docs/theory.md 12,
// T 49-T 51), private to the library: the layout of z, the state at z, z's rates, the state at
// rest in L and the offset of one configuration from another. The linearization and the
// relative equilibria are both written against these.
#pragma once

#include <string>
#include <vector>

#include "chain/workspace.hpp"
#include "tethys/model.hpp"
#include "tethys/orbit.hpp"

namespace tethys::detail {

/// The local orbital frame at t (T 49): L (its columns in P), its angular velocity w = h / r^2
/// and the rate of w (P axes; h = r x v is constant on the Kepler orbit).
struct OrbitalFrame {
  Mat3 L = Mat3::Identity();
  Vec3 w = Vec3::Zero(), w_dot = Vec3::Zero();
};
OrbitalFrame orbitalFrameAt(const OrbitState& o);

/// What a configuration coordinate of z is.
enum class RelativeCoordinate {
  kRootPosition,    // a free first link's position in L, radial or normal [m]
  kRootAlongTrack,  // its position along track [m] (neutral on the circular orbit)
  kAngle,           // a body's rotation or a tether's pitch or roll [rad]
  kLongitudinal,    // a tether's longitudinal modal coordinate [m]
  kTransverse,      // a tether's in-plane or out-of-plane modal coordinate [m]
};

/// Where each link's relative coordinates sit in z = [configuration (nq); rates (nq); actuators
/// (na)], their names and sizes.
struct RelativeLayout {
  std::vector<int> q_start;  // per link: its first configuration coordinate in z
  std::vector<int> act_y;    // per actuator entry of z: its index in y
  int nq = 0, na = 0;
  std::vector<std::string> names;
  std::vector<int> link;
  std::vector<double> scale;             // per entry of z: its characteristic size (T 52)
  std::vector<RelativeCoordinate> kind;  // per configuration coordinate
};
/// The layout at the state y (a mode's size is the larger of its coordinate in y and 1e-3 l);
/// n [rad/s] scales the rates.
RelativeLayout relativeLayout(const Model& model, const VecX& y, double n);
/// Refuses (AnalysisLimitError, naming `what`) a dense analysis of rl larger than
/// limits::kMaxDenseDimension.
void requireDenseSize(const RelativeLayout& rl, const char* what);

/// The state at relative coordinates z about the point y0 (T 50).
VecX stateAt(const Model& model, const RelativeLayout& rl, const OrbitalFrame& F, const VecX& y0,
             const VecX& z);

/// zdot at z (T 50): the derivative at stateAt(z) in the relative coordinates. Throws
/// std::invalid_argument if the state is not finite.
VecX relativeRate(const Model& model, Workspace& ws, const RelativeLayout& rl,
                  const OrbitalFrame& F, double t, const VecX& y0, const VecX& z);

/// y with the configuration rates of the links in `links` (every link if empty) zero relative
/// to L: a body turning with L, a tether's pitch rate L's, its roll and modal rates zero, a
/// free root at rest in Hill's frame (T 53). Positions, attitudes and actuators are kept.
VecX atRestInOrbitalFrame(const Model& model, const OrbitalFrame& F, const VecX& y,
                          const std::vector<bool>& links = {});

/// The configuration part of z that takes y_from to y_to (the inverse of stateAt for the
/// configuration): a body's rotation vector log(T_from^T T_to), a tether's angles wrapped to
/// (-pi, pi], modal coordinates, a free root's offset in L.
VecX configurationOffset(const Model& model, const RelativeLayout& rl, const OrbitalFrame& F,
                         const VecX& y_from, const VecX& y_to);

}  // namespace tethys::detail
