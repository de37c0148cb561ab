// The geomagnetic field (docs/theory.md 11.5): a spherical-harmonic internal field evaluated in
// Cartesian coordinates by the recursions of Montenbruck and Gill ("Satellite Orbits", 2000,
// 3.2.4-3.2.5: the functions V_nm, W_nm of T 42 and the gradient of T 43), with IGRF-14's
// coefficients (igrf14.cpp) converted from Schmidt's semi-normalization.
#include <cmath>

#include "tethys/environment.hpp"

namespace tethys {

namespace {

constexpr int kMaxTerms = kIgrfMaxDegree + 2;  // V_nm, W_nm to degree n + 1

int coefficientIndex(int n, int m) {
  return n * (n + 1) / 2 + m;
}

// V_nm = (a/r)^(n+1) P_nm(z/r) cos(m lambda), W_nm the same with sin (T 42), n <= degree.
struct Harmonics {
  double V[kMaxTerms][kMaxTerms], W[kMaxTerms][kMaxTerms];
};
void harmonics(double a, const Vec3& r, int degree, Harmonics& h) {
  const double r2 = r.squaredNorm();
  const double x0 = r.x() * a / r2, y0 = r.y() * a / r2, z0 = r.z() * a / r2, a2 = a * a / r2;
  h.V[0][0] = a / std::sqrt(r2);
  h.W[0][0] = 0.0;
  for (int m = 0; m <= degree; ++m) {
    if (m > 0) {  // the sectorial term from the previous one
      const double Vp = h.V[m - 1][m - 1], Wp = h.W[m - 1][m - 1];
      h.V[m][m] = (2 * m - 1) * (x0 * Vp - y0 * Wp);
      h.W[m][m] = (2 * m - 1) * (x0 * Wp + y0 * Vp);
    }
    for (int n = m + 1; n <= degree; ++n) {
      const double c1 = double(2 * n - 1) / (n - m), c2 = double(n + m - 1) / (n - m);
      const double V2 = n - 2 >= m ? h.V[n - 2][m] : 0.0, W2 = n - 2 >= m ? h.W[n - 2][m] : 0.0;
      h.V[n][m] = c1 * z0 * h.V[n - 1][m] - c2 * a2 * V2;
      h.W[n][m] = c1 * z0 * h.W[n - 1][m] - c2 * a2 * W2;
    }
  }
}

}  // namespace

double decimalYear(double julian_date) {
  const auto newYear = [](int y) { return julianDate(y, 1, 1); };
  int year = static_cast<int>(std::floor(2000.0 + (julian_date - 2451544.5) / 365.25));
  if (julian_date < newYear(year)) --year;
  if (julian_date >= newYear(year + 1)) ++year;
  return year + (julian_date - newYear(year)) / (newYear(year + 1) - newYear(year));
}

MagneticField igrfField(double year, int degree, bool axial) {
  MagneticField f;
  f.degree = axial ? 1 : degree;
  const int size = coefficientIndex(f.degree, f.degree) + 1;
  f.c.assign(size, 0.0);
  f.s.assign(size, 0.0);
  for (int n = 1; n <= f.degree; ++n) {
    for (int m = 0; m <= n; ++m) {
      if (axial && m > 0) continue;
      double g, h;
      igrfGaussCoefficients(year, n, m, g, h);
      // Schmidt: P_n^m = sqrt(2 (n-m)! / (n+m)!) P_nm for m > 0 (T 41).
      double schmidt = 1.0;
      if (m > 0) {
        double ratio = 1.0;  // (n-m)! / (n+m)!
        for (int j = n - m + 1; j <= n + m; ++j) ratio /= j;
        schmidt = std::sqrt(2.0 * ratio);
      }
      f.c[coefficientIndex(n, m)] = 1e-9 * g * schmidt;
      f.s[coefficientIndex(n, m)] = 1e-9 * h * schmidt;
    }
  }
  return f;
}

Vec3 dipoleVector(const MagneticField& f) {
  if (f.degree < 1) return Vec3::Zero();
  // Schmidt's factor of (1, 1) is sqrt(2 0! / 2!) = 1: c and s are g and h there.
  return Vec3(f.c[coefficientIndex(1, 1)], f.s[coefficientIndex(1, 1)],
              f.c[coefficientIndex(1, 0)]);
}

Vec3 dipoleFieldAt(const Vec3& G, double a, const Vec3& r) {
  return dipoleFieldAt(G, a, r, 1.0 / r.norm());
}

Vec3 dipoleFieldAt(const Vec3& G, double a, const Vec3& r, double inv_r) {
  const double a_r = a * inv_r, a3_r3 = a_r * a_r * a_r;
  return a3_r3 * ((3.0 * G.dot(r) * inv_r * inv_r) * r - G);
}

double magneticPotential(const MagneticField& f, const Vec3& r) {
  Harmonics h;
  harmonics(f.radius, r, f.degree, h);
  double V = 0.0;
  for (int n = 1; n <= f.degree; ++n)
    for (int m = 0; m <= n; ++m) {
      const int i = coefficientIndex(n, m);
      V += f.c[i] * h.V[n][m] + f.s[i] * h.W[n][m];
    }
  return f.radius * V;
}

Vec3 magneticFieldAt(const MagneticField& f, const Vec3& r) {
  Harmonics h;
  harmonics(f.radius, r, f.degree + 1, h);
  // grad V (T 43), term by term; B = -grad V.
  Vec3 grad = Vec3::Zero();
  for (int n = 1; n <= f.degree; ++n) {
    for (int m = 0; m <= n; ++m) {
      const int i = coefficientIndex(n, m);
      const double C = f.c[i], S = f.s[i];
      if (m == 0) {
        grad.x() -= C * h.V[n + 1][1];
        grad.y() -= C * h.W[n + 1][1];
      } else {
        const double fac = (n - m + 1) * (n - m + 2);  // (n - m + 2)! / (n - m)!
        grad.x() += 0.5 * (-C * h.V[n + 1][m + 1] - S * h.W[n + 1][m + 1] +
                           fac * (C * h.V[n + 1][m - 1] + S * h.W[n + 1][m - 1]));
        grad.y() += 0.5 * (-C * h.W[n + 1][m + 1] + S * h.V[n + 1][m + 1] +
                           fac * (-C * h.W[n + 1][m - 1] + S * h.V[n + 1][m - 1]));
      }
      grad.z() += (n - m + 1) * (-C * h.V[n + 1][m] - S * h.W[n + 1][m]);
    }
  }
  return -grad;
}

}  // namespace tethys
