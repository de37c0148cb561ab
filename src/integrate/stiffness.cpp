#include "integrate/stiffness.hpp"

#include <algorithm>

namespace tethys::detail {

bool StiffnessMonitor::stiff(double h, Workspace& ws, double t, const double* y) {
  if (steps_.size() < static_cast<size_t>(kWindow))
    steps_.push_back(h);
  else
    steps_[count_ % kWindow] = h;
  ++count_;
  if (count_ < kFirst || (count_ - kFirst) % kInterval != 0) return false;
  // omega_max at the present state (lengths and tensions change it: a retrieval stiffens).
  if (!evaluateDerivative(model_, ws, t, y, ydot_.data())) return false;
  matrix_.capture(ws);
  omega_max_ = matrix_.fastestElasticFrequency();
  std::vector<double> sorted = steps_;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  held_ = sorted[sorted.size() / 2] * omega_max_;
  return held_ >= kHeldShare * kStabilityBound;
}

}  // namespace tethys::detail
