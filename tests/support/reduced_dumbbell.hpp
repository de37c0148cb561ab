// The reduced planar model of a reeled dumbbell (docs/theory.md T 27) and tethys's run of the
// dumbbell it reduces (tests only).
#pragma once

#include <cmath>
#include <string>

#include "tethys/dynamics.hpp"
#include "tethys/spec.hpp"

namespace tethys::testing {

/// The station with a light, inextensible tether (no modes) from its centre of mass to a
/// 500 kg point-like subsatellite, pinned to its circular orbit: the planar dumbbell of the
/// reduced model (T 27) to within the tether's mass (rho l / m_sub = 2e-5).
SystemSpec reeledDumbbell(ReelMode mode, double l0);
/// reeledDumbbell on a tension reel from l(0) at rest tracking l_ref (T 78) with k_l = 2,
/// k_r = 1, its tether of 1e-7 kg/m, the reel down to 100 m.
SystemSpec trackingDumbbell(double l0, double reference);
constexpr double kDumbbellTipMass = 500.0;  // [kg]

/// The reduced planar model (T 27): point mass m on a massless tether of length l from a point
/// on a circular orbit (rate n), pitch theta from the local vertical, tension T(l, l', theta):
///   l'' = l [(theta' + n)^2 - n^2 + 3 n^2 cos^2 theta] - T / m,
///   theta'' = -2 (l'/l) (theta' + n) - 3 n^2 sin theta cos theta.
/// Given the orbit's radius r0 (> 0), the gravity is the point mass's exactly rather than its
/// gradient (mu = n^2 r0^3, R the tip's distance from Earth's centre, R^2 = r0^2 + 2 r0 l cos
/// theta + l^2; from m R'' = -mu m R / R^3 - T e along and across the tether):
///   l'' = l (theta' + n)^2 - mu (r0 cos theta + l) / R^3 + n^2 r0 cos theta - T / m,
///   theta'' = [(mu / R^3 - n^2) r0 sin theta - 2 l' (theta' + n)] / l,
/// which the gradient's form approximates to O(l / r0).
struct Planar {
  double l, ldot, theta, thetadot;
};
/// l'' + T / m: the tether's acceleration with no tension (of the exact gravity if r0 > 0).
inline double planarFreeAcceleration(const Planar& s, double n, double r0) {
  const double c = std::cos(s.theta), w = s.thetadot + n;
  if (r0 <= 0.0) return s.l * (w * w - n * n + 3 * n * n * c * c);
  const double mu = n * n * r0 * r0 * r0;
  const double R = std::sqrt(r0 * r0 + 2 * r0 * s.l * c + s.l * s.l);
  return s.l * w * w - mu * (r0 * c + s.l) / (R * R * R) + n * n * r0 * c;
}
/// The tension that holds l still.
inline double planarHoldingTension(const Planar& s, double n, double m, double r0 = 0.0) {
  return m * planarFreeAcceleration(s, n, r0);
}
/// The model's rates (l', l'', theta', theta'') at s under the tension T [N].
inline Planar planarRates(const Planar& s, double n, double m, double T, double r0 = 0.0) {
  const double sn = std::sin(s.theta), w = s.thetadot + n;
  double thetaddot = -2.0 * s.ldot / s.l * w - 3 * n * n * sn * std::cos(s.theta);
  if (r0 > 0.0) {
    const double mu = n * n * r0 * r0 * r0;
    const double R = std::sqrt(r0 * r0 + 2 * r0 * s.l * std::cos(s.theta) + s.l * s.l);
    thetaddot = ((mu / (R * R * R) - n * n) * r0 * sn - 2.0 * s.ldot * w) / s.l;
  }
  return Planar{s.ldot, planarFreeAcceleration(s, n, r0) - T / m, s.thetadot, thetaddot};
}
/// One classical RK4 step of h from (x, t) under tension(state, t) [N].
template <class Tension>
Planar planarStep(const Planar& x, double n, double m, double t, double h, Tension tension,
                  double r0 = 0.0) {
  auto f = [&](const Planar& s, double ts) { return planarRates(s, n, m, tension(s, ts), r0); };
  auto axpy = [](const Planar& a, double k, const Planar& d) {
    return Planar{a.l + k * d.l, a.ldot + k * d.ldot, a.theta + k * d.theta,
                  a.thetadot + k * d.thetadot};
  };
  const Planar k1 = f(x, t), k2 = f(axpy(x, h / 2, k1), t + h / 2),
               k3 = f(axpy(x, h / 2, k2), t + h / 2), k4 = f(axpy(x, h, k3), t + h);
  return Planar{
      x.l + h / 6 * (k1.l + 2 * k2.l + 2 * k3.l + k4.l),
      x.ldot + h / 6 * (k1.ldot + 2 * k2.ldot + 2 * k3.ldot + k4.ldot),
      x.theta + h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta),
      x.thetadot + h / 6 * (k1.thetadot + 2 * k2.thetadot + 2 * k3.thetadot + k4.thetadot)};
}
/// The model from x over `duration` by RK4 with 0.05 s steps (error ~(n h)^4: far below 1e-9).
template <class Tension>
Planar planarRun(Planar x, double n, double m, double duration, Tension tension) {
  const double h = 0.05;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int i = 0; i < steps; ++i) x = planarStep(x, n, m, i * h, h, tension);
  return x;
}

struct TethysPlanar {
  bool ok = false;
  std::string error;
  Planar end;
};
/// tethys's run of a dumbbell (rtol = atol = 1e-10): length and libration at the end.
TethysPlanar tethysRun(const SystemSpec& s, double duration, const ControlFunction& law = {});

}  // namespace tethys::testing
