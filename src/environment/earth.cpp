// The Earth's orientation and the frames of the environment (docs/theory.md 11.1): epochs,
// sidereal time, the Earth-fixed frame, geodetic coordinates and osculating elements.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tethys/environment.hpp"
#include "tethys/orbit.hpp"

namespace tethys {

namespace {

bool isLeap(int y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}

// Reads exactly `digits` decimal digits at text[pos].
bool readDigits(const std::string& text, size_t pos, int digits, int& value) {
  if (pos + digits > text.size()) return false;
  value = 0;
  for (int i = 0; i < digits; ++i) {
    const char c = text[pos + i];
    if (c < '0' || c > '9') return false;
    value = 10 * value + (c - '0');
  }
  return true;
}

}  // namespace

bool parseEpoch(const std::string& text, double& julian_date) {
  // YYYY-MM-DDThh:mm:ss[.fff...]Z
  int y, mo, d, h, mi, s;
  if (!readDigits(text, 0, 4, y) || text.size() < 20 || text[4] != '-' ||
      !readDigits(text, 5, 2, mo) || text[7] != '-' || !readDigits(text, 8, 2, d) ||
      text[10] != 'T' || !readDigits(text, 11, 2, h) || text[13] != ':' ||
      !readDigits(text, 14, 2, mi) || text[16] != ':' || !readDigits(text, 17, 2, s))
    return false;
  size_t pos = 19;
  double fraction = 0.0, scale = 0.1;
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    const size_t start = pos;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
      fraction += scale * (text[pos] - '0');
      scale *= 0.1;
      ++pos;
    }
    if (pos == start) return false;
  }
  if (pos + 1 != text.size() || text[pos] != 'Z') return false;
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (y < 1900 || y > 2100 || mo < 1 || mo > 12 || d < 1 || h > 23 || mi > 59 || s > 59)
    return false;
  if (d > kDays[mo - 1] + (mo == 2 && isLeap(y) ? 1 : 0)) return false;
  julian_date = julianDate(y, mo, d) + ((s + fraction) / 3600.0 + mi / 60.0 + h) / 24.0;
  return true;
}

double julianDate(int year, int month, int day) {
  // Vallado, "Fundamentals of Astrodynamics and Applications", 4th ed., algorithm 14 (valid
  // 1900-2100).
  const double y = year;
  return 367.0 * y - std::floor(7.0 * (y + std::floor((month + 9) / 12.0)) / 4.0) +
         std::floor(275.0 * month / 9.0) + day + 1721013.5;
}

namespace {

// 0 h UTC of a Julian date's day, and that day's year (1900-2100).
double midnightOf(double julian_date) {
  return std::floor(julian_date - 0.5) + 0.5;
}
int yearOf(double midnight) {
  int year = static_cast<int>(std::floor(2000.0 + (midnight - 2451545.0) / 365.25));
  while (julianDate(year + 1, 1, 1) <= midnight) ++year;
  while (julianDate(year, 1, 1) > midnight) --year;
  return year;
}

}  // namespace

void dayOfYear(double julian_date, int& day_of_year, double& seconds_of_day) {
  const double midnight = midnightOf(julian_date);
  day_of_year = static_cast<int>(std::lround(midnight - julianDate(yearOf(midnight), 1, 1))) + 1;
  seconds_of_day = (julian_date - midnight) * 86400.0;
}

void calendarDate(double julian_date, int& year, int& month, int& day) {
  const double midnight = midnightOf(julian_date);
  year = yearOf(midnight);
  month = 1;
  while (month < 12 && julianDate(year, month + 1, 1) <= midnight) ++month;
  day = static_cast<int>(std::lround(midnight - julianDate(year, month, 1))) + 1;
}

double greenwichMeanSiderealAngle(double julian_date) {
  // IAU 1982 (Aoki et al. 1982; Vallado eq. 3-47), T in Julian centuries of UT1 from J2000.
  const double T = (julian_date - 2451545.0) / 36525.0;
  double seconds = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * T + 0.093104 * T * T -
                   6.2e-6 * T * T * T;
  seconds = std::fmod(seconds, 86400.0);
  if (seconds < 0.0) seconds += 86400.0;
  return seconds * (2.0 * kPi / 86400.0);
}

Mat3 EnvironmentModel::ecefFromP(const Mat3& eci_from_P, double t) const {
  return rotZ(siderealAngle(t)).transpose() * eci_from_P;
}

Geodetic geodeticFromEcef(const Vec3& r) {
  // Fixed-point iteration on the latitude (Bowring's form of the height, stable at the poles).
  const double a = kEarthRadius, f = kWgs84Flattening, e2 = f * (2.0 - f);
  Geodetic g;
  g.longitude = std::atan2(r.y(), r.x());
  const double p = std::hypot(r.x(), r.y());
  double lat = std::atan2(r.z(), p * (1.0 - e2));
  for (int i = 0; i < 10; ++i) {
    const double sl = std::sin(lat);
    const double N = a / std::sqrt(1.0 - e2 * sl * sl);
    const double next = std::atan2(r.z() + e2 * N * sl, p);
    const bool done = std::abs(next - lat) < 1e-15;
    lat = next;
    if (done) break;
  }
  const double sl = std::sin(lat), cl = std::cos(lat);
  g.latitude = lat;
  g.altitude = p * cl + r.z() * sl - a * std::sqrt(1.0 - e2 * sl * sl);
  return g;
}

OrbitalElements elementsFromCartesian(double mu, const Vec3& r, const Vec3& v) {
  OrbitalElements el;
  const Vec3 h = r.cross(v);
  const Vec3 node = Vec3::UnitZ().cross(h);  // towards the ascending node
  const double rn = r.norm(), hn = h.norm();
  const Vec3 e_vec = v.cross(h) / mu - r / rn;
  el.eccentricity = e_vec.norm();
  el.semi_major_axis = 1.0 / (2.0 / rn - v.squaredNorm() / mu);
  el.inclination = std::acos(std::clamp(h.z() / hn, -1.0, 1.0));
  const double nn = node.norm();
  const bool equatorial = nn < 1e-12 * hn, circular = el.eccentricity < 1e-11;
  el.raan = equatorial ? 0.0 : std::atan2(node.y(), node.x());
  // Angles in the orbit plane from the node line (or from x for an equatorial orbit).
  const Vec3 ref = equatorial ? Vec3::UnitX() : Vec3(node / nn);
  const Vec3 ref_perp = (h / hn).cross(ref);
  auto angle = [&](const Vec3& u) { return std::atan2(u.dot(ref_perp), u.dot(ref)); };
  el.arg_perigee = circular ? 0.0 : angle(e_vec);
  el.true_anomaly = angle(r) - el.arg_perigee;
  el.true_anomaly = std::remainder(el.true_anomaly, 2.0 * kPi);
  return el;
}

}  // namespace tethys
