// Linearization of the state derivative and the system's natural modes (docs/theory.md 12).
//
// The motion is linearized in coordinates relative to the local orbital frame L of the
// reference orbit (x radial, y along track, z orbit normal), where a relative equilibrium is a
// fixed point: a body's attitude as a small rotation in its own axes and its angular velocity
// relative to L, a tether's pitch and roll relative to L and their rates, modal coordinates, a
// free first link's position and velocity in L (Hill's frame), and the actuators' states.
#pragma once

#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tethys/model.hpp"

namespace tethys {

/// A = d zdot / d z at z = 0 (the given state), by fourth-order central differences (T 51).
struct Linearization {
  double t = 0.0;  // [s]
  /// z = [configuration (nq); their rates (nq); actuator states (na)]: the configuration
  /// coordinates of every link in chain order, then their rates in the same order.
  MatX A;
  int nq = 0, na = 0;
  std::vector<std::string> names;  // per entry of z, e.g. "tether.pitch", "station.rot_y_rate"
  std::vector<int> link;           // per entry of z: its link, or -1 (none)
  /// The name of participation entry c (Mode::participation: a coordinate, or an actuator state).
  const std::string& participantName(int c) const { return names[c < nq ? c : c + nq]; }
  /// zdot at z = 0: zero at a relative equilibrium (its configuration rates and accelerations
  /// say how far the state is from one).
  VecX rates;
  /// Per configuration coordinate, the length [m] that makes it an angle: 1 for an angle, the
  /// tether's length at t for a modal coordinate, the orbit's radius for a free root's position
  /// (a mode shape divided by it compares its coordinates in one unit).
  std::vector<double> angle_length;
  /// The actuator limits that clip a command at the state (e.g. "tether.reel: acceleration at
  /// its upper limit"): A is the motion with them held (T 51a); empty when none is active.
  std::vector<std::string> active_limits;
  /// The coordinates whose smallest step (1e-6 of the first) still moved a limit's state: the
  /// state is on a limit, where the motion has no derivative (A's column is a secant there).
  std::vector<std::string> steps_across_limits;
};

/// Linearizes the model's state derivative at (t, y). Throws std::invalid_argument if y is not
/// finite or has the wrong size.
Linearization linearize(const Model& model, double t, const VecX& y);

/// One eigenvalue of A with Im >= 0 (a conjugate pair once), its eigenvector and where it lives.
struct Mode {
  std::complex<double> eigenvalue;  // [1/s]
  double frequency = 0.0;           // [rad/s] |Im lambda|
  double damping_ratio = 0.0;       // -Re lambda / |lambda| (0 for lambda = 0)
  double growth_rate = 0.0;         // [1/s] Re lambda (> 0: unstable)
  Eigen::VectorXcd shape;           // the right eigenvector in z, largest entry 1
  /// Participation of each configuration coordinate (with its rate) and each actuator state:
  /// |v_i w_i| of the right and left eigenvectors (Perez-Arriaga), summed over a coordinate and
  /// its rate, normalized to a sum of 1. Size nq + na.
  std::vector<double> participation;
  int dominant = -1;  // the coordinate (index into participation) that takes part most
};

/// The modes of a linearization, sorted by frequency (then by growth rate).
std::vector<Mode> naturalModes(const Linearization& lin);

/// A mode grows: Re lambda above the differences' noise (about 1e-9 of |lambda|, T 52) by a
/// factor 10; n [rad/s] is the orbit's mean motion (the scale of a zero eigenvalue).
bool isGrowing(const Mode& mode, double n);

/// Settings of the relative-equilibrium search (docs/theory.md 12.4).
struct EquilibriumOptions {
  /// Per link: its configuration is solved (the others are held as given, with their rates).
  /// Empty: every link.
  std::vector<bool> solve_links;
  int max_iterations = 100;  // per phase (the longitudinal modes, then everything; T 54)
  /// Converged when every solved coordinate's acceleration relative to L is below this times
  /// n^2 and the coordinate's size (a radian, or 1e-3 of a tether's length for a mode), or when
  /// Newton's step is below 1e-9 of every size (the residual is then rounding: measured up to
  /// 2e-10 on Fig. 5's system, 1.3e-8 on a stiff random chain) (T 54).
  double tolerance = 1e-9;
  /// findEquilibria: after the starts, recombine the links' configurations (T 55a).
  bool recombine = true;
  /// findEquilibria: asked before each start; false stops the search (Ctrl-C). Optional.
  std::function<bool()> keep_going;
};

/// A dense analysis larger than limits::kMaxDenseDimension, or of a system the relative
/// coordinates do not cover (a bead tether: theory.md 15.6), refused before any work.
class AnalysisLimitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The result of Newton's iteration from one start (T 53-T 55).
struct Equilibrium {
  bool converged = false;
  VecX y;                 // the last iterate: the solved links at rest relative to L
  double residual = 0.0;  // the largest scaled acceleration of a solved coordinate (T 54)
  std::string worst;      // that coordinate's name
  int iterations = 0;
  /// Directions in which the holding forces do not change (the Jacobian's rank deficiency at
  /// the last iterate: an axisymmetric body's spin angle, a free chain's place along track).
  int neutral_directions = 0;
  std::string message;  // why it did not converge (empty when it did)
};

/// Newton's iteration on the accelerations of the solved coordinates relative to L, from
/// `start` at time t (T 53-T 55). Throws std::invalid_argument for a start of the wrong size,
/// not finite, or options that make no sense.
Equilibrium findEquilibrium(const Model& model, double t, const VecX& start,
                            const EquilibriumOptions& options = {});

/// An equilibrium found from several starts, with its stability.
struct DistinctEquilibrium {
  Equilibrium equilibrium;
  int starts = 0;                // how many starts converged to it
  int unstable_modes = 0;        // growing modes of its linearization (isGrowing)
  double max_growth_rate = 0.0;  // [1/s] the largest Re lambda
  /// Every tether is stretched along its whole length (isSlack false): a cable can hang so. A
  /// compressed one is an equilibrium of the model's bar, not of a cable (T 55a).
  bool taut = true;
};
struct EquilibriumSearch {
  std::vector<DistinctEquilibrium> distinct;  // in the order first found
  bool stopped = false;       // options.keep_going said stop: what was found before it
  int not_converged = 0;      // starts that did not converge
  Equilibrium best_failure;   // the one of them with the smallest residual
  int recombined_starts = 0;  // starts made by recombining links' configurations (T 55a)
  int taut() const;           // how many of the distinct equilibria are taut
};

/// findEquilibrium from every start, then (options.recombine) from starts that recombine the
/// links' configurations of the taut equilibria found, until no new combination is left (T 55a);
/// converged results whose configurations differ by less than 1e-6 of each coordinate's size
/// are one equilibrium (T 55).
EquilibriumSearch findEquilibria(const Model& model, double t, const std::vector<VecX>& starts,
                                 const EquilibriumOptions& options = {});

/// `count` starts about y: the solved links' bodies at attitudes uniform on SO(3) (Shoemake),
/// their tethers at pitch uniform in (-180, 180] deg and roll in (-90, 90) deg, everything else
/// as in y; reproducible from the seed on every platform.
std::vector<VecX> randomStarts(const Model& model, double t, const VecX& y, int count,
                               unsigned long long seed, const EquilibriumOptions& options = {});

/// The configuration of y relative to L at t, by the linearization's coordinate names: a body's
/// 3-2-1 pitch, roll, yaw relative to L [rad], a tether's pitch and roll [rad] and modal
/// coordinates [m], a free root's position in L [m].
std::vector<std::pair<std::string, double>> configurationInOrbitalFrame(const Model& model,
                                                                        double t, const VecX& y);

}  // namespace tethys
