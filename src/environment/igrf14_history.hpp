// IGRF-14's models before 2020.0, at their 5-year epochs (igrf14_history.cpp). Private to the
// library.
#pragma once

#include <span>

namespace tethys::detail {

struct IgrfEpoch {
  double year;
  int degree;       // 10 until 1995, 13 from 2000
  const double* g;  // [nT] at index n (n + 1) / 2 + m, to `degree`
  const double* h;
  double g_at(int n, int m) const;  // (0 beyond the degree)
  double h_at(int n, int m) const;
};

/// 1900.0, 1905.0, ..., 2015.0 (IGRF 1900-1940, DGRF 1945-2015).
std::span<const IgrfEpoch> igrf14History();

}  // namespace tethys::detail
