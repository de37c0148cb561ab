#include "run_series.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tethys::testing {

Series runSeries(const Model& model, const VecX& y0, const SimulationSpec& sim) {
  Series s;
  const OutputTable table(model);
  Workspace ws(model);
  std::vector<double> row;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    table.row(model, ws, t, y, row);
    for (size_t i = 0; i < row.size(); ++i) s.columns[table.columns()[i]].push_back(row[i]);
    return true;
  };
  s.result = simulate(model, sim, y0, cb);
  return s;
}

double meanPeriod(const std::vector<double>& t, const std::vector<double>& x, double t_from) {
  std::vector<double> tt, xx;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_from) tt.push_back(t[i]), xx.push_back(x[i]);
  const double mean = std::accumulate(xx.begin(), xx.end(), 0.0) / xx.size();
  std::vector<double> crossings;
  for (size_t i = 1; i < xx.size(); ++i) {
    const double a = xx[i - 1] - mean, b = xx[i] - mean;
    if (a < 0 && b >= 0) crossings.push_back(tt[i - 1] + (tt[i] - tt[i - 1]) * (-a) / (b - a));
  }
  if (crossings.size() < 2) return 0.0;
  return (crossings.back() - crossings.front()) / (crossings.size() - 1);
}

LineFit lineFit(const std::vector<double>& t, const std::vector<double>& v) {
  const double n = static_cast<double>(t.size());
  double st = 0, sv = 0, stt = 0, stv = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sv += v[i];
    stt += t[i] * t[i];
    stv += t[i] * v[i];
  }
  LineFit f;
  f.slope = (n * stv - st * sv) / (n * stt - st * st);
  f.offset = (sv - f.slope * st) / n;
  for (size_t i = 0; i < t.size(); ++i)
    f.worst_residual = std::max(f.worst_residual, std::abs(v[i] - f.offset - f.slope * t[i]));
  return f;
}

}  // namespace tethys::testing
