// `integrator: auto` (docs/theory.md 14.5): the explicit method's steps watched against the
// stability bound that the chain's fastest elastic mode sets, and a switch to the implicit method
// once they are held there. Private to the library.
#pragma once

#include <vector>

#include "chain/newton_matrix.hpp"
#include "tethys/checkpoint.hpp"
#include "tethys/dynamics.hpp"

namespace tethys::detail {

class StiffnessMonitor {
 public:
  /// Every `interval` accepted steps from the `first`-th on, the median of the last `window` of
  /// them is compared with the bound (T 62).
  static constexpr int kFirst = 200, kInterval = 1000, kWindow = 100;
  /// [-] h omega_max of the bound, Hairer's for Dormand-Prince 5(4), and the share of it at which
  /// the explicit steps count as held by it.
  static constexpr double kStabilityBound = 3.25, kHeldShare = 0.8;

  explicit StiffnessMonitor(const Model& model)
      : model_(model), matrix_(model), ydot_(VecX::Zero(model.stateSize())) {}
  /// After each accepted explicit step of size h [s] that ended at (t, y): true once the steps
  /// are held by the bound (the run should go on with the implicit method). Evaluates the
  /// derivative with ws at the checks.
  bool stiff(double h, Workspace& ws, double t, const double* y);
  /// [rad/s] omega_max at the last check (0 before the first), and h omega_max of its median step.
  double fastestFrequency() const { return omega_max_; }
  double medianStepTimesFrequency() const { return held_; }
  /// What it has seen, and the restoring of it (a continuation, theory.md 7.2).
  StiffnessProgress progress() const { return {steps_, count_, omega_max_, held_}; }
  void restore(const StiffnessProgress& p) {
    steps_ = p.steps;
    count_ = p.count;
    omega_max_ = p.omega_max;
    held_ = p.held;
  }

 private:
  const Model& model_;
  NewtonMatrix matrix_;        // for omega_max (T 61)
  VecX ydot_;                  // the check's derivative (scratch)
  std::vector<double> steps_;  // the last kWindow steps [s], a ring
  long count_ = 0;
  double omega_max_ = 0.0, held_ = 0.0;
};

}  // namespace tethys::detail
