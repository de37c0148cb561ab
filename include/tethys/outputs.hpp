// Derived quantities at an output time: named columns with units (see docs/scenario.md).
#pragma once

#include <string>
#include <vector>

#include "tethys/dynamics.hpp"
#include "tethys/invariants.hpp"

namespace tethys {

/// Per-tether physical quantities (after evaluateDerivative).
struct TetherOutputs {
  double stretch_tip = 0.0;   // [m] u(l)
  double inplane_mid = 0.0;   // [m] v(l/2)
  double outplane_mid = 0.0;  // [m] w(l/2)
  double tension_base = 0.0;  // [N] EA eps(0)
  double tension_tip = 0.0;   // [N] EA eps(l)
  double min_strain = 0.0;    // [-] smallest strain on 65 points along the tether
  double length_force = 0.0;  // [N] f_l: generalized force the reel applies on l (eq. for l)
  double reel_power = 0.0;    // [W] f_l ldot
};

TetherOutputs tetherOutputs(const Model& model, const Workspace& ws, int k);

/// Power of the prescribed relative motions [W]: reels (f_l ldot) and offset drives (joint force
/// . T ddot). Then dE/dt = P - 2 W with a free first link, and d(E - n H_z)/dt = P - 2 W with a
/// first link pinned to a circular orbit (its constraint does no work in the rotating frame).
double prescribedPower(const Model& model, const Workspace& ws);

/// Local orbital frame (columns x radial, y along-track, z orbit normal, in P) used for the
/// angles: the pinned link's orbit, or the centre of mass's osculating orbit.
Mat3 localOrbitalFrame(const Model& model, const Workspace& ws, const Invariants& inv);

class OutputTable {
 public:
  explicit OutputTable(const Model& model);
  const std::vector<std::string>& columns() const { return columns_; }
  /// Evaluates the state (the workspace is overwritten) and fills one row.
  void row(const Model& model, Workspace& ws, double t, const double* y,
           std::vector<double>& out) const;
  int index(const std::string& name) const;

 private:
  std::vector<std::string> columns_;
};

}  // namespace tethys
