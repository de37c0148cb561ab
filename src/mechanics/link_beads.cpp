// A bead tether's masses and segments (docs/theory.md 15, T 91-T 93).
#include "mechanics/link_beads.hpp"

#include <algorithm>
#include <cmath>

#include "compile/compile.hpp"

namespace tethys::detail {

BeadMasses beadMasses(const TetherModel& tm, double l) {
  BeadMasses m;
  m.segment_length = l / tm.beads;
  m.inner = tm.density * m.segment_length;
  m.exit = 0.5 * m.inner;
  m.last = 0.5 * m.inner;
  return m;
}

namespace {

// [N s] The damping coefficient c_d = EA eta_d / omega_d of eqs. (20)-(21) (theory.md 3.4), as
// the assumed-mode tether's: one W per unit length for both models.
double dampingCoefficient(const TetherModel& tm, double l) {
  return tm.damping > 0.0 ? tm.ea * tm.damping / tetherDampingFrequency(tm, l) : 0.0;
}

}  // namespace

void beadSegments(const TetherModel& tm, double l, const Mat3X& offset, const Mat3X& rel_velocity,
                  BeadSegments& out) {
  const int n = tm.beads;
  const double L = l / n, c_d = dampingCoefficient(tm, l);
  for (int j = 0; j < n; ++j) {
    // Segment j + 1 of T 93 joins point j (the exit for j = 0, s = w = 0) and bead j + 1.
    const Vec3 d = j == 0 ? Vec3(offset.col(0)) : Vec3(offset.col(j) - offset.col(j - 1));
    const Vec3 dv =
        j == 0 ? Vec3(rel_velocity.col(0)) : Vec3(rel_velocity.col(j) - rel_velocity.col(j - 1));
    const double stretched = d.norm();
    const Vec3 e = stretched > 0.0 ? Vec3(d / stretched) : Vec3::Zero();
    const double eps = stretched / L - 1.0, eps_rate = e.dot(dv) / L;
    out.strain[j] = eps;
    out.strain_rate[j] = eps_rate;
    out.direction.col(j) = e;
    out.tension[j] = eps > 0.0 ? tm.ea * eps + c_d * eps_rate : 0.0;
  }
}

void beadSegmentJacobians(const TetherModel& tm, double l, const BeadSegments& s,
                          std::vector<Mat3>& stiffness, std::vector<Mat3>& damping) {
  const int n = tm.beads;
  const double L = l / n, c_d = dampingCoefficient(tm, l);
  for (int j = 0; j < n; ++j) {
    stiffness[j].setZero();
    damping[j].setZero();
    if (!(s.strain[j] > 0.0)) continue;
    const Vec3 e = s.direction.col(j);
    const Mat3 axial = e * e.transpose();
    const double stretched = L * (1.0 + s.strain[j]);  // |d_j|
    stiffness[j] = tm.ea / L * axial + tm.ea * s.strain[j] / stretched * (Mat3::Identity() - axial);
    damping[j] = c_d / L * axial;
  }
}

Mat3 beadChordFrame(const Vec3& tip) {
  const Vec3 x = tip.normalized();
  Vec3 y = Vec3::UnitZ().cross(x);
  y = y.norm() > 1e-12 ? Vec3(y.normalized()) : Vec3::UnitY();
  Mat3 frame;
  frame << x, y, x.cross(y);
  return frame;
}

Vec3 beadChordRate(const Vec3& tip, const Vec3& tip_velocity) {
  const double chord = tip.norm();
  const Vec3 x = tip / chord;
  return (tip_velocity - x * x.dot(tip_velocity)) / chord;
}

int beadSegmentAt(int beads, double xi) {
  return std::min(static_cast<int>(std::clamp(xi, 0.0, 1.0) * beads), beads - 1);
}

Vec3 beadPointAt(const Mat3X& offset, double xi) {
  const int n = static_cast<int>(offset.cols()), j = beadSegmentAt(n, xi);
  const Vec3 a = j == 0 ? Vec3::Zero() : Vec3(offset.col(j - 1));  // segment j: point j to j + 1
  return a + (std::clamp(xi, 0.0, 1.0) * n - j) * (Vec3(offset.col(j)) - a);
}

double beadStrainEnergy(const TetherModel& tm, double l, const BeadSegments& s) {
  const double L = l / tm.beads;
  double v = 0.0;
  for (int j = 0; j < tm.beads; ++j)
    if (s.strain[j] > 0.0) v += 0.5 * tm.ea * L * s.strain[j] * s.strain[j];
  return v;
}

double beadDissipation(const TetherModel& tm, double l, const BeadSegments& s) {
  const double L = l / tm.beads, c_d = dampingCoefficient(tm, l);
  double w = 0.0;
  for (int j = 0; j < tm.beads; ++j)
    if (s.strain[j] > 0.0) w += 0.5 * c_d * L * s.strain_rate[j] * s.strain_rate[j];
  return w;
}

}  // namespace tethys::detail
