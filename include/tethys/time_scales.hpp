// What `tethys check` reports beyond the model itself: the static equilibrium stretch of every
// tether and the natural time scales of the system, as estimates from closed forms
// (docs/theory.md 6). They are per-link estimates, not the coupled system's modes.
#pragma once

#include <string>
#include <vector>

#include "tethys/spec.hpp"

namespace tethys {

struct TimeScale {
  double period = 0.0;  // [s]
  std::string what;     // e.g. "orbit", "tether first longitudinal mode"
};

struct TetherEquilibrium {
  std::string name;
  double length = 0.0;        // [m] l(0)
  double stretch_tip = 0.0;   // [m] u(l) at the static equilibrium
  double tension_base = 0.0;  // [N] at the root there (T 20)
  /// A bead tether (theory.md 15), which starts unstretched: stretch_tip and tension_base are
  /// then the vertical gravity gradient's estimate, T = 3 n^2 l (m_r + rho l / 2), T l / EA.
  bool estimated = false;
};

struct StaticEstimates {
  /// Empty when the equilibrium was found; else why not (the time scales are then empty too).
  std::string equilibrium_error;
  std::vector<TetherEquilibrium> tethers;
  /// Sorted, fastest first:
  ///   orbit: 2 pi / n; libration of a tether in pitch 2 pi / (sqrt(3) n), in roll 2 pi / (2 n);
  ///   a rigid body's free pitch libration 2 pi / (n sqrt(3 (I_yy - I_xx) / I_zz)) where real;
  ///   a tether's first longitudinal mode 2 pi sqrt(l m_r / EA), m_r the reduced mass of the
  ///   chain above and below it plus a third of the tether's mass (Rayleigh);
  ///   its first transverse (string) mode 2 l / sqrt(T / rho) at the root tension T.
  std::vector<TimeScale> scales;
};

/// The spec's static equilibrium (every longitudinal mode at equilibrium, the rest as given)
/// and the time scales above. Throws SpecError if the spec itself is invalid.
StaticEstimates staticEstimates(const SystemSpec& spec);

}  // namespace tethys
