// NRLMSISE-00 (nrlmsise00.hpp; docs/theory.md 11.4, T 86). The model is defined by NRL's
// distribution: its temperature profile (Bates above the lower boundary, cubic splines in the
// inverse temperature below), each species' diffusive and mixed densities joined at the
// turbopause, and the spherical-harmonic expansions G(L) of their variations with latitude,
// season, local time, solar flux and magnetic activity. The constants below (the degree to
// radian factor 1.74533e-2, the day and hour rates 1.72142e-2 and 0.2618) are the model's own
// truncated values: its published test outputs depend on them. Everything is computed in the
// model's units (km, cm^-3, g/cm^3) and converted at the end.
#include "environment/nrlmsise00.hpp"

#include <algorithm>
#include <cmath>

namespace tethys {

namespace {

constexpr double kDegToRadMsis = 1.74533E-2;  // (the model's value)
constexpr double kDayRate = 1.72142E-2;       // [rad/day] 2 pi / 365
constexpr double kHourRate = 0.2618;          // [rad/h] 2 pi / 24
constexpr double kSecondRate = 7.2722E-5;     // [rad/s] 2 pi / 86400
constexpr double kGasConstant = 831.4;        // R in the model's units
constexpr double kAmu = 1.66E-24;             // [g] the model's atomic mass unit

// A cubic spline through (x, y), n <= 10 nodes, with the end slopes yp1 and ypn (>= 1e30: a
// natural end): its second derivatives y2 (Numerical Recipes' tridiagonal sweep).
void splineSecondDerivatives(const double* x, const double* y, int n, double yp1, double ypn,
                             double* y2) {
  double u[10];
  if (yp1 > 0.99E30) {
    y2[0] = 0.0;
    u[0] = 0.0;
  } else {
    y2[0] = -0.5;
    u[0] = (3.0 / (x[1] - x[0])) * ((y[1] - y[0]) / (x[1] - x[0]) - yp1);
  }
  for (int i = 1; i < n - 1; ++i) {
    const double sig = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1]);
    const double p = sig * y2[i - 1] + 2.0;
    y2[i] = (sig - 1.0) / p;
    u[i] = (6.0 * ((y[i + 1] - y[i]) / (x[i + 1] - x[i]) - (y[i] - y[i - 1]) / (x[i] - x[i - 1])) /
                (x[i + 1] - x[i - 1]) -
            sig * u[i - 1]) /
           p;
  }
  double qn = 0.0, un = 0.0;
  if (ypn <= 0.99E30) {
    qn = 0.5;
    un = (3.0 / (x[n - 1] - x[n - 2])) * (ypn - (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]));
  }
  y2[n - 1] = (un - qn * u[n - 2]) / (qn * y2[n - 2] + 1.0);
  for (int k = n - 2; k >= 0; --k) y2[k] = y2[k] * y2[k + 1] + u[k];
}

// The spline's value at x.
double splineValue(const double* xa, const double* ya, const double* y2a, int n, double x) {
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const int k = (hi + lo) / 2;
    (xa[k] > x ? hi : lo) = k;
  }
  const double h = xa[hi] - xa[lo];
  const double a = (xa[hi] - x) / h, b = (x - xa[lo]) / h;
  return a * ya[lo] + b * ya[hi] +
         ((a * a * a - a) * y2a[lo] + (b * b * b - b) * y2a[hi]) * h * h / 6.0;
}

// The spline's integral from xa[0] to x (the last interval extrapolated beyond its node).
double splineIntegral(const double* xa, const double* ya, const double* y2a, int n, double x) {
  double sum = 0.0;
  for (int lo = 0, hi = 1; x > xa[lo] && hi < n; ++lo, ++hi) {
    const double xx = hi < n - 1 ? std::min(x, xa[hi]) : x;
    const double h = xa[hi] - xa[lo];
    const double a = (xa[hi] - xx) / h, b = (xx - xa[lo]) / h;
    const double a2 = a * a, b2 = b * b;
    sum += ((1.0 - a2) * ya[lo] / 2.0 + b2 * ya[hi] / 2.0 +
            ((-(1.0 + a2 * a2) / 4.0 + a2 / 2.0) * y2a[lo] + (b2 * b2 / 4.0 - b2 / 2.0) * y2a[hi]) *
                h * h / 6.0) *
           h;
  }
  return sum;
}

// The chemistry and dissociation corrections of the densities near the turbopause.
double correction(double alt, double r, double h1, double zh) {
  const double e = (alt - zh) / h1;
  if (e > 70.0) return 1.0;
  if (e < -70.0) return std::exp(r);
  return std::exp(r / (1.0 + std::exp(e)));
}
double correction2(double alt, double r, double h1, double zh, double h2) {
  const double e1 = (alt - zh) / h1, e2 = (alt - zh) / h2;
  if (e1 > 70.0 || e2 > 70.0) return 1.0;
  if (e1 < -70.0 && e2 < -70.0) return std::exp(r);
  return std::exp(r / (1.0 + 0.5 * (std::exp(e1) + std::exp(e2))));
}

// The diffusive density dd and the fully mixed one dm joined over the turbopause (zhm its scale
// length, xmm the mixed molecular weight, xm the species').
double joined(double dd, double dm, double zhm, double xmm, double xm) {
  const double a = zhm / (xmm - xm);
  if (!(dm > 0.0 && dd > 0.0)) {
    if (dd == 0.0 && dm == 0.0) dd = 1.0;
    if (dm == 0.0) return dd;
    if (dd == 0.0) return dm;
  }
  const double ylog = a * std::log(dm / dd);
  if (ylog < -10.0) return dd;
  if (ylog > 10.0) return dm;
  return dd * std::pow(1.0 + std::exp(ylog), 1.0 / a);
}

// The 3-hour magnetic activity's functions (the model's eqs. A24a-d).
double apFunction(double a, const double* p) {
  const double p24 = std::abs(p[24] < 1.0E-4 ? 1.0E-4 : p[24]);
  return a - 4.0 + (p[25] - 1.0) * (a - 4.0 + (std::exp(-p24 * (a - 4.0)) - 1.0) / p24);
}
double apHistory(double ex, const double* p, const std::array<double, 7>& ap) {
  const double sum = 1.0 + (1.0 - std::pow(ex, 19.0)) / (1.0 - ex) * std::sqrt(ex);
  return (apFunction(ap[1], p) +
          (apFunction(ap[2], p) * ex + apFunction(ap[3], p) * ex * ex +
           apFunction(ap[4], p) * std::pow(ex, 3.0) +
           (apFunction(ap[5], p) * std::pow(ex, 4.0) + apFunction(ap[6], p) * std::pow(ex, 12.0)) *
               (1.0 - std::pow(ex, 8.0)) / (1.0 - ex))) /
         sum;
}

// One node profile at z: the inverse temperature a cubic spline in the geopotential height over
// the nodes zn (descending from zn[0]; its end slopes from tgn), its temperature there and, for
// a density, the spline's integral up to z with what the hydrostatic exponent multiplies it by.
struct NodeFit {
  double tz;        // [K] at z
  double t1;        // [K] at zn[0]
  double zgdif;     // the geopotential span of the nodes
  double glb;       // gravity at zn[0] (0 unless the integral is asked for)
  double integral;  // of the spline from zn[0] to z (0 unless asked for)
};
// One evaluation: what the model's Fortran keeps in its common blocks between its routines
// (the Legendre functions and local-time harmonics, the magnetic activity of the last G(L),
// the temperature nodes), here the members of one object that lives for one call.
class Evaluation {
 public:
  explicit Evaluation(const MsisInput& in) : in_(in), c_(msis::coefficients()) {}
  MsisOutput run();

 private:
  double zeta(double zz, double zl) const { return (zz - zl) * (re_ + zl) / (re_ + zz); }
  double scaleHeight(double alt, double xm, double temp) const {
    const double g = gsurf_ / std::pow(1.0 + alt / re_, 2.0);
    return kGasConstant * temp / (g * xm);
  }
  void harmonics();
  double globe(const double* p);
  double globeLower(const double* p) const;
  double densityUpper(double alt, double dlb, double tinf, double tlb, double xm, double alpha,
                      double& tz, double zlb, double s2);
  double densityLower(double alt, double d0, double xm, double& tz) const;
  template <int mn>
  NodeFit nodeFit(double z, const double* zn, const double* tn, const double* tgn,
                  bool integral) const;
  template <int mn>
  double nodeProfile(double alt, const double* zn, const double* tn, const double* tgn, double xm,
                     double d0, double& tz) const;
  void thermosphere(double alt);

  const MsisInput& in_;
  const msis::Coefficients& c_;
  double gsurf_ = 0.0, re_ = 0.0;  // gravity at the surface [cm/s^2], effective radius [km]
  double plg_[4][9] = {};          // associated Legendre functions of the latitude
  double ctloc_ = 0, stloc_ = 0, c2tloc_ = 0, s2tloc_ = 0, c3tloc_ = 0, s3tloc_ = 0;
  double clon_ = 0, slon_ = 0;     // the longitude's cosine and sine
  double dfa_ = 0.0;               // F10.7A - 150
  double apdf_ = 0.0, apt_ = 0.0;  // the magnetic activity of the last G(L) (daily, 3-hour)
  // The temperature nodes: the lower thermosphere (zn1), the middle atmosphere (zn2), the
  // lower atmosphere (zn3).
  double zn1_[5] = {120.0, 110.0, 100.0, 90.0, 72.5};
  double tn1_[5] = {}, tgn1_[2] = {};
  static constexpr double kZn2[4] = {72.5, 55.0, 45.0, 32.5};
  static constexpr double kZn3[5] = {32.5, 20.0, 15.0, 10.0, 0.0};
  double tn2_[4] = {}, tgn2_[2] = {}, tn3_[5] = {}, tgn3_[2] = {};
  // The thermosphere's results [cm^-3] (d: He, O, N2, O2, Ar, mass, H, N, anomalous O).
  double d_[9] = {};
  double tinf_ = 0.0, tz_ = 0.0;
  double dm28_ = 0.0;  // N2's fully mixed density at the altitude
};

// The Legendre functions of the latitude and the harmonics of the local time, which every G(L)
// of one evaluation shares (the model's GLOBE7 recomputes them at each call, to the same
// values), and F10.7A - 150.
void Evaluation::harmonics() {
  const double tloc = in_.local_solar_time_h;
  const double c = std::sin(in_.latitude_deg * kDegToRadMsis);
  const double s = std::cos(in_.latitude_deg * kDegToRadMsis);
  const double c2 = c * c, c4 = c2 * c2, s2 = s * s;
  double(&plg)[4][9] = plg_;
  plg[0][1] = c;
  plg[0][2] = 0.5 * (3.0 * c2 - 1.0);
  plg[0][3] = 0.5 * (5.0 * c * c2 - 3.0 * c);
  plg[0][4] = (35.0 * c4 - 30.0 * c2 + 3.0) / 8.0;
  plg[0][5] = (63.0 * c2 * c2 * c - 70.0 * c2 * c + 15.0 * c) / 8.0;
  plg[0][6] = (11.0 * c * plg[0][5] - 5.0 * plg[0][4]) / 6.0;
  plg[1][1] = s;
  plg[1][2] = 3.0 * c * s;
  plg[1][3] = 1.5 * (5.0 * c2 - 1.0) * s;
  plg[1][4] = 2.5 * (7.0 * c2 * c - 3.0 * c) * s;
  plg[1][5] = 1.875 * (21.0 * c4 - 14.0 * c2 + 1.0) * s;
  plg[1][6] = (11.0 * c * plg[1][5] - 6.0 * plg[1][4]) / 5.0;
  plg[2][2] = 3.0 * s2;
  plg[2][3] = 15.0 * s2 * c;
  plg[2][4] = 7.5 * (7.0 * c2 - 1.0) * s2;
  plg[2][5] = 3.0 * c * plg[2][4] - 2.0 * plg[2][3];
  plg[2][6] = (11.0 * c * plg[2][5] - 7.0 * plg[2][4]) / 4.0;
  plg[2][7] = (13.0 * c * plg[2][6] - 8.0 * plg[2][5]) / 5.0;
  plg[3][3] = 15.0 * s2 * s;
  plg[3][4] = 105.0 * s2 * s * c;
  plg[3][5] = (9.0 * c * plg[3][4] - 7.0 * plg[3][3]) / 2.0;
  plg[3][6] = (11.0 * c * plg[3][5] - 8.0 * plg[3][4]) / 3.0;
  stloc_ = std::sin(kHourRate * tloc);
  ctloc_ = std::cos(kHourRate * tloc);
  s2tloc_ = std::sin(2.0 * kHourRate * tloc);
  c2tloc_ = std::cos(2.0 * kHourRate * tloc);
  s3tloc_ = std::sin(3.0 * kHourRate * tloc);
  c3tloc_ = std::cos(3.0 * kHourRate * tloc);
  dfa_ = in_.f107a - 150.0;
  clon_ = std::cos(kDegToRadMsis * in_.longitude_deg);
  slon_ = std::sin(kDegToRadMsis * in_.longitude_deg);
}

// G(L), the upper atmosphere's expansion of a parameter's variations (the model's GLOBE7).
double Evaluation::globe(const double* p) {
  const double tloc = in_.local_solar_time_h;
  const double(&plg)[4][9] = plg_;
  const double doy = in_.day_of_year;
  const double cd32 = std::cos(kDayRate * (doy - p[31]));
  const double cd18 = std::cos(2.0 * kDayRate * (doy - p[17]));
  const double cd14 = std::cos(kDayRate * (doy - p[13]));
  const double cd39 = std::cos(2.0 * kDayRate * (doy - p[38]));
  double t[14] = {};
  // F10.7
  const double df = in_.f107 - in_.f107a;
  t[0] = p[19] * df * (1.0 + p[59] * dfa_) + p[20] * df * df + p[21] * dfa_ + p[29] * dfa_ * dfa_;
  const double f1 = 1.0 + (p[47] * dfa_ + p[19] * df + p[20] * df * df);
  const double f2 = 1.0 + (p[49] * dfa_ + p[19] * df + p[20] * df * df);
  // time independent; symmetrical and asymmetrical annual and semiannual
  t[1] = (p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6]) + p[14] * plg[0][2] * dfa_ +
         p[26] * plg[0][1];
  t[2] = p[18] * cd32;
  t[3] = (p[15] + p[16] * plg[0][2]) * cd18;
  t[4] = f1 * (p[9] * plg[0][1] + p[10] * plg[0][3]) * cd14;
  t[5] = p[37] * plg[0][1] * cd39;
  // diurnal, semidiurnal, terdiurnal
  {
    const double t71 = p[11] * plg[1][2] * cd14, t72 = p[12] * plg[1][2] * cd14;
    t[6] = f2 * ((p[3] * plg[1][1] + p[4] * plg[1][3] + p[27] * plg[1][5] + t71) * ctloc_ +
                 (p[6] * plg[1][1] + p[7] * plg[1][3] + p[28] * plg[1][5] + t72) * stloc_);
    const double t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14;
    const double t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14;
    t[7] = f2 * ((p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * c2tloc_ +
                 (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * s2tloc_);
    t[13] = f2 * ((p[39] * plg[3][3] + (p[93] * plg[3][4] + p[46] * plg[3][6]) * cd14) * s3tloc_ +
                  (p[40] * plg[3][3] + (p[94] * plg[3][4] + p[48] * plg[3][6]) * cd14) * c3tloc_);
  }
  // magnetic activity: the 3-hour history, or the daily Ap
  const double lon = in_.longitude_deg;
  if (in_.use_ap_history) {
    if (p[51] != 0.0) {
      double ex = std::exp(-10800.0 * std::abs(p[51]) /
                           (1.0 + p[138] * (45.0 - std::abs(in_.latitude_deg))));
      ex = std::min(ex, 0.99999);
      apt_ = apHistory(ex, p, in_.ap_history);
      t[8] = apt_ * (p[50] + p[96] * plg[0][2] + p[54] * plg[0][4] +
                     (p[125] * plg[0][1] + p[126] * plg[0][3] + p[127] * plg[0][5]) * cd14 +
                     (p[128] * plg[1][1] + p[129] * plg[1][3] + p[130] * plg[1][5]) *
                         std::cos(kHourRate * (tloc - p[131])));
    }
  } else {
    const double apd = in_.ap - 4.0;
    const double p44 = p[43] < 0.0 ? 1.0E-5 : p[43], p45 = p[44];
    apdf_ = apd + (p45 - 1.0) * (apd + (std::exp(-p44 * apd) - 1.0) / p44);
    t[8] = apdf_ * (p[32] + p[45] * plg[0][2] + p[34] * plg[0][4] +
                    (p[100] * plg[0][1] + p[101] * plg[0][3] + p[102] * plg[0][5]) * cd14 +
                    (p[121] * plg[1][1] + p[122] * plg[1][3] + p[123] * plg[1][5]) *
                        std::cos(kHourRate * (tloc - p[124])));
  }
  // longitudinal
  const double clon = clon_, slon = slon_;
  t[10] = (1.0 + p[80] * dfa_) *
          ((p[64] * plg[1][2] + p[65] * plg[1][4] + p[66] * plg[1][6] + p[103] * plg[1][1] +
            p[104] * plg[1][3] + p[105] * plg[1][5] +
            (p[109] * plg[1][1] + p[110] * plg[1][3] + p[111] * plg[1][5]) * cd14) *
               clon +
           (p[90] * plg[1][2] + p[91] * plg[1][4] + p[92] * plg[1][6] + p[106] * plg[1][1] +
            p[107] * plg[1][3] + p[108] * plg[1][5] +
            (p[112] * plg[1][1] + p[113] * plg[1][3] + p[114] * plg[1][5]) * cd14) *
               slon);
  // universal time, and mixed with longitude
  const double sec = in_.ut_s;
  t[11] = (1.0 + p[95] * plg[0][1]) * (1.0 + p[81] * dfa_) * (1.0 + p[119] * plg[0][1] * cd14) *
          ((p[68] * plg[0][1] + p[69] * plg[0][3] + p[70] * plg[0][5]) *
           std::cos(kSecondRate * (sec - p[71])));
  t[11] += (p[76] * plg[2][3] + p[77] * plg[2][5] + p[78] * plg[2][7]) *
           std::cos(kSecondRate * (sec - p[79]) + 2.0 * kDegToRadMsis * lon) *
           (1.0 + p[137] * dfa_);
  // universal time and longitude with the magnetic activity
  if (in_.use_ap_history) {
    if (p[51] != 0.0)
      t[12] = apt_ * (1.0 + p[132] * plg[0][1]) *
                  ((p[52] * plg[1][2] + p[98] * plg[1][4] + p[67] * plg[1][6]) *
                   std::cos(kDegToRadMsis * (lon - p[97]))) +
              apt_ * (p[133] * plg[1][1] + p[134] * plg[1][3] + p[135] * plg[1][5]) * cd14 *
                  std::cos(kDegToRadMsis * (lon - p[136])) +
              apt_ * (p[55] * plg[0][1] + p[56] * plg[0][3] + p[57] * plg[0][5]) *
                  std::cos(kSecondRate * (sec - p[58]));
  } else {
    t[12] = apdf_ * (1.0 + p[120] * plg[0][1]) *
                ((p[60] * plg[1][2] + p[61] * plg[1][4] + p[62] * plg[1][6]) *
                 std::cos(kDegToRadMsis * (lon - p[63]))) +
            apdf_ * (p[115] * plg[1][1] + p[116] * plg[1][3] + p[117] * plg[1][5]) * cd14 *
                std::cos(kDegToRadMsis * (lon - p[118])) +
            apdf_ * (p[83] * plg[0][1] + p[84] * plg[0][3] + p[85] * plg[0][5]) *
                std::cos(kSecondRate * (sec - p[75]));
  }
  double g = p[30];
  for (const double term : t) g += term;
  return g;
}

// The lower atmosphere's G(L) (the model's GLOB7S): the harmonics and the magnetic activity of
// the last G(L).
double Evaluation::globeLower(const double* p) const {
  const double(&plg)[4][9] = plg_;
  const double doy = in_.day_of_year;
  const double cd32 = std::cos(kDayRate * (doy - p[31]));
  const double cd18 = std::cos(2.0 * kDayRate * (doy - p[17]));
  const double cd14 = std::cos(kDayRate * (doy - p[13]));
  const double cd39 = std::cos(2.0 * kDayRate * (doy - p[38]));
  double t[14] = {};
  t[0] = p[21] * dfa_;
  t[1] = p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6] + p[26] * plg[0][1] +
         p[14] * plg[0][3] + p[59] * plg[0][5];
  t[2] = (p[18] + p[47] * plg[0][2] + p[29] * plg[0][4]) * cd32;
  t[3] = (p[15] + p[16] * plg[0][2] + p[30] * plg[0][4]) * cd18;
  t[4] = (p[9] * plg[0][1] + p[10] * plg[0][3] + p[20] * plg[0][5]) * cd14;
  t[5] = p[37] * plg[0][1] * cd39;
  const double t71 = p[11] * plg[1][2] * cd14, t72 = p[12] * plg[1][2] * cd14;
  t[6] = (p[3] * plg[1][1] + p[4] * plg[1][3] + t71) * ctloc_ +
         (p[6] * plg[1][1] + p[7] * plg[1][3] + t72) * stloc_;
  const double t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14;
  const double t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14;
  t[7] = (p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * c2tloc_ +
         (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * s2tloc_;
  t[13] = p[39] * plg[3][3] * s3tloc_ + p[40] * plg[3][3] * c3tloc_;
  t[8] = in_.use_ap_history ? p[50] * apt_ + p[96] * plg[0][2] * apt_
                            : apdf_ * (p[32] + p[45] * plg[0][2]);
  t[10] = (1.0 +
           plg[0][1] * (p[80] * std::cos(kDayRate * (doy - p[81])) +
                        p[85] * std::cos(2.0 * kDayRate * (doy - p[86]))) +
           p[83] * std::cos(kDayRate * (doy - p[84])) +
           p[87] * std::cos(2.0 * kDayRate * (doy - p[88]))) *
          ((p[64] * plg[1][2] + p[65] * plg[1][4] + p[66] * plg[1][6] + p[74] * plg[1][1] +
            p[75] * plg[1][3] + p[76] * plg[1][5]) *
               clon_ +
           (p[90] * plg[1][2] + p[91] * plg[1][4] + p[92] * plg[1][6] + p[77] * plg[1][1] +
            p[78] * plg[1][3] + p[79] * plg[1][5]) *
               slon_);
  double g = 0.0;
  for (const double term : t) g += term;
  return g;
}

template <int mn>
inline NodeFit Evaluation::nodeFit(double z, const double* zn, const double* tn, const double* tgn,
                                   bool integral) const {
  NodeFit fit{};
  const double z1 = zn[0], z2 = zn[mn - 1];
  const double t2 = tn[mn - 1];
  fit.t1 = tn[0];
  const double zg = zeta(z, z1);
  fit.zgdif = zeta(z2, z1);
  double xs[mn], ys[mn], y2[mn];
  for (int k = 0; k < mn; ++k) {
    xs[k] = zeta(zn[k], z1) / fit.zgdif;
    ys[k] = 1.0 / tn[k];
  }
  const double yd1 = -tgn[0] / (fit.t1 * fit.t1) * fit.zgdif;
  const double yd2 = -tgn[1] / (t2 * t2) * fit.zgdif * std::pow((re_ + z2) / (re_ + z1), 2.0);
  splineSecondDerivatives(xs, ys, mn, yd1, yd2, y2);
  const double x = zg / fit.zgdif;
  fit.tz = 1.0 / splineValue(xs, ys, y2, mn, x);
  if (!integral) return fit;
  fit.glb = gsurf_ / std::pow(1.0 + z1 / re_, 2.0);
  fit.integral = splineIntegral(xs, ys, y2, mn, x);
  return fit;
}

// The temperature (xm = 0) or density of one node profile from d0 at zn[0] by hydrostatic
// integration (the model's DENSM, for either of its two ranges).
template <int mn>
double Evaluation::nodeProfile(double z, const double* zn, const double* tn, const double* tgn,
                               double xm, double d0, double& tz) const {
  const NodeFit fit = nodeFit<mn>(z, zn, tn, tgn, xm != 0.0);
  tz = fit.tz;
  if (xm == 0.0) return d0;
  const double gamm = xm * fit.glb * fit.zgdif / kGasConstant;
  const double expl = std::min(gamm * fit.integral, 50.0);
  return d0 * (fit.t1 / tz) * std::exp(-expl);
}

// Below 72.5 km (the model's DENSM): the middle atmosphere's nodes, then the lower one's.
double Evaluation::densityLower(double alt, double d0, double xm, double& tz) const {
  if (alt > kZn2[0]) return xm == 0.0 ? tz : d0;
  double d = nodeProfile<4>(std::max(alt, kZn2[3]), kZn2, tn2_, tgn2_, xm, d0, tz);
  if (alt > kZn3[0]) return xm == 0.0 ? tz : d;
  d = nodeProfile<5>(alt, kZn3, tn3_, tgn3_, xm, d, tz);
  return xm == 0.0 ? tz : d;
}

// Above the lower thermosphere's lowest node (the model's DENSU): Bates's temperature profile
// above za, the lower thermosphere's spline below it (whose top node and slope it sets).
double Evaluation::densityUpper(double alt, double dlb, double tinf, double tlb, double xm,
                                double alpha, double& tz, double zlb, double s2) {
  const double za = zn1_[0];
  const double z = std::max(alt, za);
  const double zg2 = zeta(z, zlb);
  const double tt = tinf - (tinf - tlb) * std::exp(-s2 * zg2);  // Bates
  tz = tt;
  NodeFit below{};
  if (alt < za) {
    tgn1_[0] = (tinf - tt) * s2 * std::pow((re_ + zlb) / (re_ + za), 2.0);
    tn1_[0] = tt;
    below = nodeFit<5>(std::max(alt, zn1_[4]), zn1_, tn1_, tgn1_, xm != 0.0);
    tz = below.tz;
  }
  if (xm == 0.0) return tz;
  // the density above za
  const double glb = gsurf_ / std::pow(1.0 + zlb / re_, 2.0);
  const double gamma = xm * glb / (s2 * kGasConstant * tinf);
  double expl = std::exp(-s2 * gamma * zg2);
  if (expl > 50.0 || tt <= 0.0) expl = 50.0;
  const double above = dlb * std::pow(tlb / tt, 1.0 + alpha + gamma) * expl;
  if (alt >= za) return above;
  // and below it
  const double gamm = xm * below.glb * below.zgdif / kGasConstant;
  expl = gamm * below.integral;
  if (expl > 50.0 || tz <= 0.0) expl = 50.0;
  return above * std::pow(below.t1 / tz, 1.0 + alpha) * std::exp(-expl);
}

// The thermosphere, alt >= 72.5 km (the model's GTS7): d_, tinf_, tz_ and dm28_.
void Evaluation::thermosphere(double z) {
  const msis::Coefficients& c = c_;
  const double* const* pd = c.pd;
  const double* const* pdl = c.pdl;
  const double* const* pdm = c.pdm;
  const double* ptm = c.ptm;
  constexpr double kAlpha[9] = {-0.38, 0.0, 0.0, 0.0, 0.17, 0.0, -0.38, 0.0, 0.0};
  constexpr double kAltl[8] = {200.0, 300.0, 160.0, 250.0, 240.0, 450.0, 320.0, 450.0};
  const double za = pdl[1][15];
  zn1_[0] = za;
  // the exospheric temperature, the gradient and temperature at the lower boundary
  tinf_ = z > za ? ptm[0] * c.pt[0] * (1.0 + globe(c.pt)) : ptm[0] * c.pt[0];
  const double g0 = z > zn1_[4] ? ptm[3] * c.ps[0] * (1.0 + globe(c.ps)) : ptm[3] * c.ps[0];
  const double tlb = ptm[1] * (1.0 + globe(pd[3])) * pd[3][0];
  const double s = g0 / (tinf_ - tlb);
  // the lower thermosphere's node temperatures (their variations only below 300 km)
  const bool low = z < 300.0;
  auto node = [&](double base, const double* p) {
    return base * p[0] / (1.0 - (low ? globeLower(p) : 0.0));
  };
  tn1_[1] = node(ptm[6], c.ptl[0]);
  tn1_[2] = node(ptm[2], c.ptl[1]);
  tn1_[3] = node(ptm[7], c.ptl[2]);
  tn1_[4] = node(ptm[4], c.ptl[3]);
  tgn1_[1] = ptm[8] * c.pma[8][0] * (1.0 + (low ? globeLower(c.pma[8]) : 0.0)) * tn1_[4] * tn1_[4] /
             std::pow(ptm[4] * c.ptl[3][0], 2.0);
  const double g28 = globe(pd[2]);
  // the turbopause's height
  const double zhf = pdl[1][24] * (1.0 + pdl[0][24] * std::sin(kDegToRadMsis * in_.latitude_deg) *
                                             std::cos(kDayRate * (in_.day_of_year - c.pt[13])));
  const double xmm = pdm[2][4];
  const double zlb = ptm[5];
  double tz = 0.0;
  auto diffusive = [&](double dlb, double xm, double alpha) {
    return densityUpper(z, dlb, tinf_, tlb, xm, alpha, tz, zlb, s);
  };
  // N2: diffusive at the altitude, mixed below 160 km
  const double db28 = pdm[2][0] * std::exp(g28) * pd[2][0];
  d_[2] = diffusive(db28, 28.0, kAlpha[2]);
  const double zh28 = pdm[2][2] * zhf, zhm28 = pdm[2][3] * pdl[1][5];
  const double b28 = densityUpper(zh28, db28, tinf_, tlb, 28.0 - xmm, kAlpha[2] - 1.0, tz, zlb, s);
  if (z <= kAltl[2]) {
    dm28_ = densityUpper(z, b28, tinf_, tlb, xmm, kAlpha[2], tz, zlb, s);
    d_[2] = joined(d_[2], dm28_, zhm28, xmm, 28.0);
  }
  // A species (its G(L) p, its row m of PDM: the lower boundary and the mixing; its weight xm):
  // diffusive at the altitude, and below its altitude altl (`mixes`) joined to its fully mixed
  // profile; b its mixed density at its turbopause height (0 where it does not mix).
  struct Species {
    double d = 0.0, b = 0.0;
  };
  auto species = [&](const double* p, int m, double xm, double alpha, bool mixes) {
    Species sp;
    const double db = pdm[m][0] * std::exp(globe(p)) * p[0];
    sp.d = diffusive(db, xm, alpha);
    if (!mixes) return sp;
    sp.b = densityUpper(pdm[m][2], db, tinf_, tlb, xm - xmm, alpha - 1.0, tz, zlb, s);
    const double dm = densityUpper(z, sp.b, tinf_, tlb, xmm, 0.0, tz, zlb, s);
    sp.d = joined(sp.d, dm, zhm28, xmm, xm);
    return sp;
  };
  // Its correction to its mixing ratio at the ground (PDM's times `ratio`; the transition's
  // height and scale from PDL's hl and zl), and its chemistry's (PDL's r, hl, zl).
  auto groundRatio = [&](const Species& sp, int m, double ratio, double hl, double zl) {
    return correction(z, std::log(b28 * pdm[m][1] * ratio / sp.b), pdm[m][5] * hl, pdm[m][4] * zl);
  };
  auto chemistry = [&](int m, double r, double hl, double zl) {
    return correction(z, pdm[m][3] * r, pdm[m][7] * hl, pdm[m][6] * zl);
  };
  // He, O, O2, Ar, H, N (in the model's order: each G(L) sets the magnetic activity the lower
  // thermosphere's nodes read)
  const Species he = species(pd[0], 0, 4.0, kAlpha[0], z < kAltl[0]);
  d_[0] = he.d;
  if (z < kAltl[0]) d_[0] *= groundRatio(he, 0, 1.0, pdl[1][1], pdl[1][0]);
  d_[1] = species(pd[1], 1, 16.0, kAlpha[1], z <= kAltl[1]).d;
  if (z <= kAltl[1]) {
    const double rl = pdm[1][1] * pdl[1][16] * (1.0 + pdl[0][23] * (in_.f107a - 150.0));
    d_[1] *=
        correction2(z, rl, pdm[1][5] * pdl[1][3], pdm[1][4] * pdl[1][2], pdm[1][5] * pdl[1][4]);
    d_[1] *= chemistry(1, pdl[1][14], pdl[1][13], pdl[1][12]);
  }
  const Species o2 = species(pd[4], 3, 32.0, kAlpha[3], z <= kAltl[3]);
  d_[3] = o2.d;
  if (z <= kAltl[3]) d_[3] *= groundRatio(o2, 3, 1.0, pdl[1][7], pdl[1][6]);
  {  // its departure from diffusive equilibrium above the lower boundary
    const double rc32 = pdm[3][3] * pdl[1][23] * (1.0 + pdl[0][23] * (in_.f107a - 150.0));
    d_[3] *= correction2(z, rc32, pdm[3][7] * pdl[1][22], pdm[3][6] * pdl[1][21],
                         pdm[3][7] * pdl[0][22]);
  }
  const Species ar = species(pd[5], 4, 40.0, kAlpha[4], z <= kAltl[4]);
  d_[4] = ar.d;
  if (z <= kAltl[4]) d_[4] *= groundRatio(ar, 4, 1.0, pdl[1][9], pdl[1][8]);
  const Species h = species(pd[6], 5, 1.0, kAlpha[6], z <= kAltl[6]);
  d_[6] = h.d;
  if (z <= kAltl[6]) {
    d_[6] *= groundRatio(h, 5, std::abs(pdl[1][17]), pdl[1][11], pdl[1][10]);
    d_[6] *= chemistry(5, pdl[1][20], pdl[1][19], pdl[1][18]);
  }
  const Species n = species(pd[7], 6, 14.0, kAlpha[7], z <= kAltl[7]);
  d_[7] = n.d;
  if (z <= kAltl[7]) {
    d_[7] *= groundRatio(n, 6, std::abs(pdl[0][2]), pdl[0][1], pdl[0][0]);
    d_[7] *= chemistry(6, pdl[0][5], pdl[0][4], pdl[0][3]);
  }
  // anomalous (hot) O
  const double db16h = pdm[7][0] * std::exp(globe(pd[8])) * pd[8][0];
  const double tho = pdm[7][9] * pdl[0][6];
  const double dd = densityUpper(z, db16h, tho, tho, 16.0, kAlpha[8], tz, zlb, s);
  const double zsht = pdm[7][5], zmho = pdm[7][4];
  const double zsho = scaleHeight(zmho, 16.0, tho);
  d_[8] = dd * std::exp(-zsht / zsho * (std::exp(-(z - zmho) / zsht) - 1.0));
  d_[5] = kAmu * (4.0 * d_[0] + 16.0 * d_[1] + 28.0 * d_[2] + 32.0 * d_[3] + 40.0 * d_[4] + d_[6] +
                  14.0 * d_[7]);
  // the temperature at the altitude (which also restores the top node the hot O's profile set)
  densityUpper(std::abs(z), 1.0, tinf_, tlb, 0.0, 0.0, tz_, zlb, s);
}

// The model's GTD7 and GTD7D.
MsisOutput Evaluation::run() {
  const msis::Coefficients& c = c_;
  {  // the latitude's gravity and effective radius
    const double c2 = std::cos(2.0 * kDegToRadMsis * in_.latitude_deg);
    gsurf_ = 980.616 * (1.0 - 0.0026373 * c2);
    re_ = 2.0 * gsurf_ / (3.085462E-6 + 2.27E-9 * c2) * 1.0E-5;
  }
  harmonics();
  const double alt = in_.altitude_km;
  thermosphere(std::max(alt, kZn2[0]));
  double d[9];
  std::copy(std::begin(d_), std::end(d_), d);
  double t_alt = tz_;
  if (alt < kZn2[0]) {
    // the middle atmosphere's nodes (inverse temperature a linear function of the harmonics)
    const double* pavgm = c.pavgm;
    const double* const* pma = c.pma;
    tgn2_[0] = tgn1_[1];
    tn2_[0] = tn1_[4];
    tn2_[1] = pma[0][0] * pavgm[0] / (1.0 - globeLower(pma[0]));
    tn2_[2] = pma[1][0] * pavgm[1] / (1.0 - globeLower(pma[1]));
    tn2_[3] = pma[2][0] * pavgm[2] / (1.0 - globeLower(pma[2]));
    tgn2_[1] = pavgm[8] * pma[9][0] * (1.0 + globeLower(pma[9])) * tn2_[3] * tn2_[3] /
               std::pow(pma[2][0] * pavgm[2], 2.0);
    tn3_[0] = tn2_[3];
    if (alt < kZn3[0]) {  // and the lower atmosphere's
      tgn3_[0] = tgn2_[1];
      for (int k = 1; k <= 4; ++k)
        tn3_[k] = pma[k + 2][0] * pavgm[k + 2] / (1.0 - globeLower(pma[k + 2]));
      tgn3_[1] = pma[7][0] * pavgm[7] * (1.0 + globeLower(pma[7])) * tn3_[4] * tn3_[4] /
                 std::pow(pma[6][0] * pavgm[6], 2.0);
    }
    // a linear transition to full mixing below 72.5 km
    constexpr double kZmix = 62.5;
    const double dmc = alt > kZmix ? 1.0 - (kZn2[0] - alt) / (kZn2[0] - kZmix) : 0.0;
    const double dz28 = d_[2];
    const double* const* pdm = c.pdm;
    double tz = 0.0;
    d[2] = densityLower(alt, dm28_, pdm[2][4], tz) * (1.0 + (d_[2] / dm28_ - 1.0) * dmc);
    auto share = [&](int species, int mix) {
      const double dmr = d_[species] / (dz28 * pdm[mix][1]) - 1.0;
      return d[2] * pdm[mix][1] * (1.0 + dmr * dmc);
    };
    d[0] = share(0, 0);
    d[3] = share(3, 3);
    d[4] = share(4, 4);
    d[1] = d[6] = d[7] = d[8] = 0.0;
    d[5] = kAmu * (4.0 * d[0] + 28.0 * d[2] + 32.0 * d[3] + 40.0 * d[4]);
    densityLower(alt, 1.0, 0.0, tz);
    t_alt = tz;
  }
  MsisOutput out;
  constexpr double kPerCm3 = 1.0E6;  // [m^-3 per cm^-3]
  out.he = d[0] * kPerCm3;
  out.o = d[1] * kPerCm3;
  out.n2 = d[2] * kPerCm3;
  out.o2 = d[3] * kPerCm3;
  out.ar = d[4] * kPerCm3;
  out.h = d[6] * kPerCm3;
  out.n = d[7] * kPerCm3;
  out.anomalous_o = d[8] * kPerCm3;
  out.mass_density = d[5] * 1.0E3;  // [kg/m^3 per g/cm^3]
  out.effective_mass_density = (d[5] + kAmu * 16.0 * d[8]) * 1.0E3;
  out.exospheric_temperature = tinf_;
  out.temperature = t_alt;
  return out;
}

}  // namespace

MsisOutput nrlmsise00(const MsisInput& in) {
  return Evaluation(in).run();
}

}  // namespace tethys
