// Runs a model and collects output columns (tests only).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys::testing {

struct Series {
  std::map<std::string, std::vector<double>> columns;
  SimulationResult result;
  const std::vector<double>& operator[](const std::string& name) const { return columns.at(name); }
};

Series runSeries(const Model& model, const VecX& y0, const SimulationSpec& sim);
/// Mean period of a signal from its upward crossings of its mean (linear interpolation) [s].
double meanPeriod(const std::vector<double>& t, const std::vector<double>& x, double t_from = 0.0);
/// The least-squares line v = offset + slope t, and the largest |residual| about it.
struct LineFit {
  double slope = 0.0, offset = 0.0, worst_residual = 0.0;
};
LineFit lineFit(const std::vector<double>& t, const std::vector<double>& v);

}  // namespace tethys::testing
