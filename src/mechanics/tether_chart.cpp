// A tether's chart and the change to a new one (tether_chart.hpp; docs/theory.md 3.6).
#include "mechanics/tether_chart.hpp"

#include <algorithm>
#include <cmath>

namespace tethys::detail {

Mat3 chartRotation(const double* c) {
  const Vec3 v(c[0], c[1], c[2]);
  const double angle = v.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

bool chartNearSingularity(const LinkModel& lm, const double* y) {
  const double beta = lm.layout.attitude.of(y)[1];
  return std::abs(std::cos(beta)) < std::cos(kChartRollLimit);
}

double switchTetherChart(const LinkModel& lm, double* y) {
  const LinkLayout& L = lm.layout;
  double* angles = L.attitude.of(y);
  double* rates = L.angular_rate.of(y);
  const double alpha = angles[0], beta = angles[1];
  const double sb = std::sin(beta), cb = std::cos(beta);
  // The new chart is the present frame (T 65): C' = C Rz(alpha) Ry(beta), alpha' = beta' = 0.
  double* chart = L.chart.of(y);
  const Mat3 T = chartRotation(chart) * pitchRollFrame(std::sin(alpha), std::cos(alpha), sb, cb);
  const Eigen::AngleAxisd new_chart(T);
  Vec3::Map(chart) = new_chart.angle() * new_chart.axis();
  angles[0] = angles[1] = 0.0;
  // omega_B = (-sb alphadot, betadot, cb alphadot) before, (0, betadot', alphadot') after: the
  // tether line turns as before, its frame's spin about the line changes by `spin` (T 66).
  const double spin = sb * rates[0];
  rates[0] *= cb;
  // Every material point keeps its velocity: the transverse modal rates take the change of
  // spin, ydot' = ydot + spin z and zdot' = zdot - spin y, mode by mode (the same V_j in y and z).
  const ModalIntegrals& mi = lm.tether.modal();
  const double* delta = L.modal.of(y);
  double* delta_rate = L.modal_rate.of(y);
  double dropped = 0.0;  // [m^2/s^2] what an unpaired mode's spin velocity leaves out
  for (int j = 0; j < std::max(mi.ny, mi.nz); ++j) {
    const bool in_plane = j < mi.ny, out_of_plane = j < mi.nz;
    const double dy = in_plane ? delta[mi.modeY(j)] : 0.0;
    const double dz = out_of_plane ? delta[mi.modeZ(j)] : 0.0;
    if (in_plane) delta_rate[mi.modeY(j)] += spin * dz;
    if (out_of_plane) delta_rate[mi.modeZ(j)] -= spin * dy;
    if (!in_plane) dropped += dz * dz;
    if (!out_of_plane) dropped += dy * dy;
  }
  // The V_j are orthonormal on [0, 1] (int V_j V_k = delta_jk), so the mean square of the
  // dropped velocity is spin^2 times the sum of the unpaired coordinates' squares.
  return 0.5 * spin * spin * dropped;
}

}  // namespace tethys::detail
