// Mean elements: the osculating orbit with the short-period terms of J_2 removed (docs/theory.md
// 11.8, T 84): Brouwer's first-order theory in Lyddane's form, regular at zero eccentricity and
// inclination.
#include <algorithm>
#include <cmath>
#include <limits>

#include "tethys/environment.hpp"

namespace tethys {

namespace {

// The mean anomaly of the true anomaly f on an ellipse of eccentricity e.
double meanAnomalyOf(double f, double e) {
  const double eta = std::sqrt(1.0 - e * e);
  const double E = std::atan2(eta * std::sin(f), e + std::cos(f));
  return E - e * std::sin(E);
}

// The true anomaly of the mean anomaly M (Kepler's equation by Newton's method from E = M + e
// sin M, converged to 1e-15 rad; at most 50 steps for e < 1).
double trueAnomalyOf(double M, double e) {
  M = std::remainder(M, 2.0 * kPi);
  double E = M + e * std::sin(M);
  for (int k = 0; k < 50; ++k) {
    const double step = (E - e * std::sin(E) - M) / (1.0 - e * std::cos(E));
    E -= step;
    if (std::abs(step) < 1e-15) break;
  }
  const double eta = std::sqrt(1.0 - e * e);
  return std::atan2(eta * std::sin(E), std::cos(E) - e);
}

// The elements in the regular set of the map (T 84): a, e (sin M, cos M), sin(i/2) (sin Omega,
// cos Omega) and lambda = M + omega + Omega. Iterations compare orbits in it.
struct Regular {
  double a, e_sin, e_cos, s_sin, s_cos, lambda;
};

Regular regularOf(const OrbitalElements& el) {
  const double M = meanAnomalyOf(el.true_anomaly, el.eccentricity);
  const double s = std::sin(0.5 * el.inclination);
  return {el.semi_major_axis,    el.eccentricity * std::sin(M), el.eccentricity * std::cos(M),
          s * std::sin(el.raan), s * std::cos(el.raan),         M + el.arg_perigee + el.raan};
}

OrbitalElements elementsOf(const Regular& x) {
  OrbitalElements el;
  el.semi_major_axis = x.a;
  el.eccentricity = std::hypot(x.e_sin, x.e_cos);
  const double M = std::atan2(x.e_sin, x.e_cos);
  el.inclination = 2.0 * std::asin(std::min(1.0, std::hypot(x.s_sin, x.s_cos)));
  el.raan = std::atan2(x.s_sin, x.s_cos);
  el.arg_perigee = std::remainder(x.lambda - M - el.raan, 2.0 * kPi);
  el.true_anomaly = trueAnomalyOf(M, el.eccentricity);
  return el;
}

// T 84: the osculating orbit of the mean orbit `m` under J_2 (the short-period terms of
// Brouwer's first-order theory in Lyddane's form), as regular elements.
Regular shortPeriodMap(const OrbitalElements& m, double j2, double radius) {
  const double a = m.semi_major_axis, e = m.eccentricity, i = m.inclination;
  const double f = m.true_anomaly, w = m.arg_perigee;
  const double M = meanAnomalyOf(f, e);
  const double eta2 = 1.0 - e * e, eta = std::sqrt(eta2);
  const double g2 = 0.5 * j2 * (radius / a) * (radius / a);  // gamma_2
  const double g2p = g2 / (eta2 * eta2);                     // gamma_2'
  const double ar = (1.0 + e * std::cos(f)) / eta2;          // a / r
  const double c = std::cos(i), c2 = c * c, s2 = 1.0 - c2;
  const double cf = std::cos(f);
  const double c2wf = std::cos(2 * w + f), c2w2f = std::cos(2 * w + 2 * f);
  const double c2w3f = std::cos(2 * w + 3 * f);
  const double s2wf = std::sin(2 * w + f), s2w2f = std::sin(2 * w + 2 * f);
  const double s2w3f = std::sin(2 * w + 3 * f);
  const double center = f - M + e * std::sin(f);  // the equation of the centre plus e sin f
  const double eta6 = eta2 * eta2 * eta2;
  const double cubic = 3.0 * cf + 3.0 * e * cf * cf + e * e * cf * cf * cf;

  const double da =
      a * g2 *
      ((3.0 * c2 - 1.0) * (ar * ar * ar - 1.0 / (eta2 * eta)) + 3.0 * s2 * ar * ar * ar * c2w2f);
  const double de = 0.5 * eta2 *
                    (g2 * ((3.0 * c2 - 1.0) / eta6 * (e * eta + e / (1.0 + eta) + cubic) +
                           3.0 * s2 / eta6 * (e + cubic) * c2w2f) -
                     g2p * s2 * (3.0 * c2wf + c2w3f));
  const double di = 0.5 * g2p * c * std::sqrt(s2) * (3.0 * c2w2f + 3.0 * e * c2wf + e * c2w3f);
  const double trig = 3.0 * s2w2f + 3.0 * e * s2wf + e * s2w3f;
  const double dnode = -0.5 * g2p * c * (6.0 * center - trig);
  const double dlambda =
      0.25 * g2p * (-6.0 * (1.0 - 5.0 * c2) * center + (3.0 - 5.0 * c2) * trig) + dnode;
  const double q = ar * ar * eta2;  // (a eta / r)^2
  const double e_dM = -0.25 * g2p * eta2 * eta *
                      (2.0 * (3.0 * c2 - 1.0) * (q + ar + 1.0) * std::sin(f) +
                       3.0 * s2 * ((1.0 - q - ar) * s2wf + (q + ar + 1.0 / 3.0) * s2w3f));

  // Lyddane's combinations: e and M through e sin M, e cos M; i and Omega through sin(i/2).
  const double sM = std::sin(M), cM = std::cos(M);
  const double sh = std::sin(0.5 * i), ch = std::cos(0.5 * i);
  const double sO = std::sin(m.raan), cO = std::cos(m.raan);
  Regular x;
  x.a = a + da;
  x.e_sin = (e + de) * sM + e_dM * cM;
  x.e_cos = (e + de) * cM - e_dM * sM;
  x.s_sin = (sh + 0.5 * ch * di) * sO + sh * dnode * cO;
  x.s_cos = (sh + 0.5 * ch * di) * cO - sh * dnode * sO;
  x.lambda = M + w + m.raan + dlambda;
  return x;
}

}  // namespace

OrbitalElements osculatingFromMean(const OrbitalElements& mean, double j2, double radius) {
  return elementsOf(shortPeriodMap(mean, j2, radius));
}

OrbitalElements meanFromOsculating(const OrbitalElements& osc, double j2, double radius) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (!(osc.closed() && osc.semi_major_axis > 0.0)) return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  // The mean orbit whose map is the osculating one: x <- x + (osc - map(x)) in the regular set,
  // from x = osc; each pass gains a factor of order J_2 (1e-3).
  const Regular target = regularOf(osc);
  Regular x = target;
  for (int k = 0; k < 20; ++k) {
    const OrbitalElements mean = elementsOf(x);
    if (!(mean.closed() && mean.semi_major_axis > 0.0)) break;
    const Regular y = shortPeriodMap(mean, j2, radius);
    const Regular dx{target.a - y.a,         target.e_sin - y.e_sin,
                     target.e_cos - y.e_cos, target.s_sin - y.s_sin,
                     target.s_cos - y.s_cos, std::remainder(target.lambda - y.lambda, 2.0 * kPi)};
    x = {x.a + dx.a,         x.e_sin + dx.e_sin, x.e_cos + dx.e_cos,
         x.s_sin + dx.s_sin, x.s_cos + dx.s_cos, x.lambda + dx.lambda};
    const double change =
        std::max({std::abs(dx.a) / target.a, std::abs(dx.e_sin), std::abs(dx.e_cos),
                  std::abs(dx.s_sin), std::abs(dx.s_cos), std::abs(dx.lambda)});
    if (change < 1e-15) break;
  }
  OrbitalElements mean = elementsOf(x);
  if (mean.raan < 0.0) mean.raan += 2.0 * kPi;
  return mean;
}

}  // namespace tethys
