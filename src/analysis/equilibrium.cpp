// Partial static equilibrium of the longitudinal modes (docs/theory.md 6): Newton on the
// holding forces of those rows.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/initial_state.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/errors.hpp"

namespace tethys::detail {

namespace {

// Newton's settings. The stretch is found to a relative 1e-11 (the step), or until the residual
// has fallen by 1e-13 (rounding of the holding forces); 30 steps is far more than the 3 to 6 that
// the shipped scenarios take, so not converging means the system has no nearby equilibrium.
constexpr int kMaxNewtonSteps = 30;
constexpr double kRelativeStep = 1e-6;        // forward-difference step, relative to the stretch
constexpr double kSmallestStretch = 1e-3;     // [m] floor of the stretch in that step
constexpr double kStepTolerance = 1e-11;      // converged: step below this times the stretch
constexpr double kSmallestScale = 1e-9;       // [m] floor of the stretch in that test
constexpr double kResidualReduction = 1e-13;  // converged: residual fallen by this factor

}  // namespace

// Partial static equilibrium (docs/theory.md section 6): the longitudinal coordinates at
// eq_index at which their equations balance while every other coordinate is held in its present
// motion (all free accelerations zero; a free chain held relative to its centre of mass). Newton
// on the holding forces of those rows, Jacobian by forward differences.
void solveLongitudinalEquilibrium(const Model& model, const std::vector<int>& eq_index, VecX& y) {
  // A tension-only tether has no stiffness at zero strain, where Newton starts; its equilibrium
  // (taut) is that of the same tether without the slack model.
  Model taut = model;
  for (LinkModel& lm : taut.links) lm.tether.tension_only = false;
  const int ne = static_cast<int>(eq_index.size());
  // A modal coordinate's rate sits at the same place in the link's modal_rate slice.
  std::vector<int> vel_index(ne);
  for (int i = 0; i < ne; ++i)
    for (const LinkModel& lm : taut.links) {
      const LinkLayout& L = lm.layout;
      if (eq_index[i] >= L.modal.start && eq_index[i] < L.modal.end())
        vel_index[i] = L.modal_rate.start + (eq_index[i] - L.modal.start) - taut.npos;
    }
  Workspace ws(taut);
  VecX holding(taut.nvel);
  auto residual = [&](const VecX& state, VecX& r) {
    holdingForces(taut, ws, 0.0, state.data(), holding);
    for (int i = 0; i < ne; ++i) r[i] = holding[vel_index[i]];
  };
  VecX r(ne), r2(ne);
  MatX Jac(ne, ne);
  double r0 = 0.0;
  for (int iter = 0; iter < kMaxNewtonSteps; ++iter) {
    residual(y, r);
    for (int j = 0; j < ne; ++j) {
      const double h = kRelativeStep * std::max(kSmallestStretch, std::abs(y[eq_index[j]]));
      VecX yp = y;
      yp[eq_index[j]] += h;
      placeFirstLink(taut, yp);
      residual(yp, r2);
      Jac.col(j) = (r2 - r) / h;
    }
    const VecX step = Jac.fullPivLu().solve(-r);
    for (int j = 0; j < ne; ++j) y[eq_index[j]] += step[j];
    placeFirstLink(taut, y);
    double scale = 0.0;
    for (int j = 0; j < ne; ++j) scale = std::max(scale, std::abs(y[eq_index[j]]));
    // Converged when the step is negligible or the residual has reached rounding (with many,
    // nearly collinear longitudinal shapes the step then wanders at 1e-15 m).
    if (iter == 0) r0 = r.cwiseAbs().maxCoeff();
    if (step.allFinite() &&
        (step.cwiseAbs().maxCoeff() <= kStepTolerance * std::max(scale, kSmallestScale) ||
         r.cwiseAbs().maxCoeff() <= kResidualReduction * r0))
      return;
  }
  // Named at the first tether that asked for it (the Newton iteration solves them together).
  for (const LinkModel& lm : model.links)
    if (lm.isTether() && lm.initial.longitudinal_equilibrium)
      throw SpecError("links." + lm.name + ".initial.longitudinal_m",
                      "static equilibrium stretch did not converge (residual " +
                          std::to_string(r.cwiseAbs().maxCoeff()) + " N after " +
                          std::to_string(kMaxNewtonSteps) + " Newton steps)");
  throw SpecError("initial.longitudinal_m", "static equilibrium stretch did not converge");
}

}  // namespace tethys::detail
