// NRLMSISE-00 (docs/theory.md 11.4, T 86) against the model's published test cases: the 17
// evaluations of its distribution's test driver and their output as the distribution prints
// it (DOCUMENTATION, section 7, of the C release 20151122 of D. Brodowski, which equals the
// Fortran distribution's but for case 4's anomalous oxygen: 2.819879e-42 there, 0 in Fortran),
// every number to its printed digits.
#include <gtest/gtest.h>

#include <cmath>

#include "environment/nrlmsise00.hpp"
#include "tethys/environment.hpp"

namespace tethys {
namespace {

// The driver's inputs: day 172, 29000 s, 400 km, 60 deg N, 70 deg W, 16 h, F10.7A = F10.7 =
// 150, Ap 4, each case changing one of them; cases 16 and 17 take the 3-hour history (all 100).
MsisInput testCase(int k) {
  MsisInput in;
  in.day_of_year = 172;
  in.ut_s = 29000.0;
  in.altitude_km = 400.0;
  in.latitude_deg = 60.0;
  in.longitude_deg = -70.0;
  in.local_solar_time_h = 16.0;
  in.f107a = 150.0;
  in.f107 = 150.0;
  in.ap = 4.0;
  switch (k) {
    case 2:
      in.day_of_year = 81;
      break;
    case 3:
      in.ut_s = 75000.0, in.altitude_km = 1000.0;
      break;
    case 4:
      in.altitude_km = 100.0;
      break;
    case 5:
      in.latitude_deg = 0.0;
      break;
    case 6:
      in.longitude_deg = 0.0;
      break;
    case 7:
      in.local_solar_time_h = 4.0;
      break;
    case 8:
      in.f107a = 70.0;
      break;
    case 9:
      in.f107 = 180.0;
      break;
    case 10:
      in.ap = 40.0;
      break;
    case 11:
      in.altitude_km = 0.0;
      break;
    case 12:
      in.altitude_km = 10.0;
      break;
    case 13:
      in.altitude_km = 30.0;
      break;
    case 14:
      in.altitude_km = 50.0;
      break;
    case 15:
      in.altitude_km = 70.0;
      break;
    case 17:
      in.altitude_km = 100.0;
      [[fallthrough]];
    case 16:
      in.use_ap_history = true;
      in.ap_history.fill(100.0);
      break;
    default:
      break;
  }
  return in;
}

// The printed output: He, O, N2, O2, Ar [cm^-3], the mass density [g/cm^3], H, N, anomalous O
// [cm^-3], the exospheric temperature and the temperature at the altitude [K].
constexpr double kPrinted[17][11] = {
    {6.665177E+05, 1.138806E+08, 1.998211E+07, 4.022764E+05, 3.557465E+03, 4.074714E-15,
     3.475312E+04, 4.095913E+06, 2.667273E+04, 1.250540E+03, 1.241416E+03},
    {3.407293E+06, 1.586333E+08, 1.391117E+07, 3.262560E+05, 1.559618E+03, 5.001846E-15,
     4.854208E+04, 4.380967E+06, 6.956682E+03, 1.166754E+03, 1.161710E+03},
    {1.123767E+05, 6.934130E+04, 4.247105E+01, 1.322750E-01, 2.618848E-05, 2.756772E-18,
     2.016750E+04, 5.741256E+03, 2.374394E+04, 1.239892E+03, 1.239891E+03},
    {5.411554E+07, 1.918893E+11, 6.115826E+12, 1.225201E+12, 6.023212E+10, 3.584426E-10,
     1.059880E+07, 2.615737E+05, 2.819879E-42, 1.027318E+03, 2.068878E+02},
    {1.851122E+06, 1.476555E+08, 1.579356E+07, 2.633795E+05, 1.588781E+03, 4.809630E-15,
     5.816167E+04, 5.478984E+06, 1.264446E+03, 1.212396E+03, 1.208135E+03},
    {8.673095E+05, 1.278862E+08, 1.822577E+07, 2.922214E+05, 2.402962E+03, 4.355866E-15,
     3.686389E+04, 3.897276E+06, 2.667273E+04, 1.220146E+03, 1.212712E+03},
    {5.776251E+05, 6.979139E+07, 1.236814E+07, 2.492868E+05, 1.405739E+03, 2.470651E-15,
     5.291986E+04, 1.069814E+06, 2.667273E+04, 1.116385E+03, 1.112999E+03},
    {3.740304E+05, 4.782720E+07, 5.240380E+06, 1.759875E+05, 5.501649E+02, 1.571889E-15,
     8.896776E+04, 1.979741E+06, 9.121815E+03, 1.031247E+03, 1.024848E+03},
    {6.748339E+05, 1.245315E+08, 2.369010E+07, 4.911583E+05, 4.578781E+03, 4.564420E-15,
     3.244595E+04, 5.370833E+06, 2.667273E+04, 1.306052E+03, 1.293374E+03},
    {5.528601E+05, 1.198041E+08, 3.495798E+07, 9.339618E+05, 1.096255E+04, 4.974543E-15,
     2.686428E+04, 4.889974E+06, 2.805445E+04, 1.361868E+03, 1.347389E+03},
    {1.375488E+14, 0.0, 2.049687E+19, 5.498695E+18, 2.451733E+17, 1.261066E-03, 0.0, 0.0, 0.0,
     1.027318E+03, 2.814648E+02},
    {4.427443E+13, 0.0, 6.597567E+18, 1.769929E+18, 7.891680E+16, 4.059139E-04, 0.0, 0.0, 0.0,
     1.027318E+03, 2.274180E+02},
    {2.127829E+12, 0.0, 3.170791E+17, 8.506280E+16, 3.792741E+15, 1.950822E-05, 0.0, 0.0, 0.0,
     1.027318E+03, 2.374389E+02},
    {1.412184E+11, 0.0, 2.104370E+16, 5.645392E+15, 2.517142E+14, 1.294709E-06, 0.0, 0.0, 0.0,
     1.027318E+03, 2.795551E+02},
    {1.254884E+10, 0.0, 1.874533E+15, 4.923051E+14, 2.239685E+13, 1.147668E-07, 0.0, 0.0, 0.0,
     1.027318E+03, 2.190732E+02},
    {5.196477E+05, 1.274494E+08, 4.850450E+07, 1.720838E+06, 2.354487E+04, 5.881940E-15,
     2.500078E+04, 6.279210E+06, 2.667273E+04, 1.426412E+03, 1.408608E+03},
    {4.260860E+07, 1.241342E+11, 4.929562E+12, 1.048407E+12, 4.993465E+10, 2.914304E-10,
     8.831229E+06, 2.252516E+05, 2.415246E-42, 1.027318E+03, 1.934071E+02}};

// Half a unit of the printed 7th significant digit (%E: one digit, a point and six).
double halfLastDigit(double printed) {
  if (printed == 0.0) return 0.0;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(printed))) - 6.0);
}

TEST(Nrlmsise00, ReproducesThePublishedTestCasesToTheirPrintedDigits) {
  const char* names[11] = {"He", "O", "N2",          "O2",   "Ar", "rho",
                           "H",  "N", "anomalous O", "Tinf", "T"};
  for (int k = 1; k <= 17; ++k) {
    const MsisOutput out = nrlmsise00(testCase(k));
    // (back to the model's cgs units: cm^-3 and g/cm^3)
    const double got[11] = {out.he * 1e-6,          out.o * 1e-6,
                            out.n2 * 1e-6,          out.o2 * 1e-6,
                            out.ar * 1e-6,          out.mass_density * 1e-3,
                            out.h * 1e-6,           out.n * 1e-6,
                            out.anomalous_o * 1e-6, out.exospheric_temperature,
                            out.temperature};
    for (int j = 0; j < 11; ++j) {
      const double want = kPrinted[k - 1][j];
      // (case 4's and 17's anomalous oxygen, 1e-42, is the underflow of a vanishing term: the
      // Fortran distribution prints 0 there; to the same relative digits as the rest)
      EXPECT_NEAR(got[j], want, halfLastDigit(want) * (1.0 + 1e-9))
          << "case " << k << " " << names[j];
    }
    // The drag's density (GTD7D) adds the anomalous oxygen's mass.
    EXPECT_NEAR(out.effective_mass_density, out.mass_density + 16.0 * 1.66E-27 * out.anomalous_o,
                1e-15 * out.effective_mass_density);
  }
}

// The day of the year and the seconds of the day of an epoch (the model's season and time).
TEST(Nrlmsise00, EpochsGiveTheDayOfTheYearAndTheTimeOfDay) {
  struct Case {
    const char* epoch;
    int day;
    double seconds;
  };
  for (const Case& c :
       {Case{"2027-01-01T00:00:00Z", 1, 0.0}, Case{"2024-12-31T12:00:00Z", 366, 43200.0},
        Case{"2026-06-21T08:03:20Z", 172, 29000.0}, Case{"2000-03-01T23:59:59Z", 61, 86399.0}}) {
    double jd = 0.0;
    ASSERT_TRUE(parseEpoch(c.epoch, jd)) << c.epoch;
    int day = 0;
    double seconds = 0.0;
    dayOfYear(jd, day, seconds);
    EXPECT_EQ(day, c.day) << c.epoch;
    EXPECT_NEAR(seconds, c.seconds, 1e-4) << c.epoch;  // (a Julian date's rounding: 20 us)
  }
}

// Through the environment: the density at an Earth-fixed point and an instant is the model's at
// that point's geodetic place, its local solar time SEC/3600 + GLONG/15 and the day taken
// continuous (the day number plus the fraction of the day).
TEST(Nrlmsise00, TheEnvironmentsDensityIsTheModelsAtThePlaceAndTime) {
  EnvironmentModel env;
  env.enabled = true;
  env.atmosphere.model = AtmosphereModel::kNrlmsise00;
  env.atmosphere.f107 = 180.0;
  env.atmosphere.f107a = 160.0;
  env.atmosphere.ap = 15.0;
  ASSERT_TRUE(parseEpoch("2026-06-21T08:03:20Z", env.epoch_jd));
  env.gmst0 = greenwichMeanSiderealAngle(env.epoch_jd);
  const double t = 5000.0;
  const EnvironmentInstant now = environmentAt(env, Mat3::Identity(), t);
  EXPECT_EQ(now.day_of_year, 172);
  EXPECT_NEAR(now.ut_s, 34000.0, 1e-4);
  // (60 deg N, 70 deg W, 400 km over the WGS-84 ellipsoid, its closed form)
  const double f = kWgs84Flattening, e2 = f * (2.0 - f);
  const double lat = 60.0 * kDegToRad, lon = -70.0 * kDegToRad, h = 400e3;
  const double N = kEarthRadius / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  const Vec3 r((N + h) * std::cos(lat) * std::cos(lon), (N + h) * std::cos(lat) * std::sin(lon),
               (N * (1.0 - e2) + h) * std::sin(lat));
  MsisInput in;
  in.day_of_year = 172.0 + now.ut_s / 86400.0;
  in.ut_s = now.ut_s;
  in.altitude_km = 400.0;
  in.latitude_deg = 60.0;
  in.longitude_deg = -70.0;
  in.local_solar_time_h = now.ut_s / 3600.0 - 70.0 / 15.0;
  in.f107 = 180.0;
  in.f107a = 160.0;
  in.ap = 15.0;
  EXPECT_NEAR(nrlmsiseDensity(now, r) / nrlmsise00(in).effective_mass_density, 1.0, 1e-9);
}

// Against Harris-Priester's mean solar activity (Montenbruck and Gill's table 3.8), the day's
// mean over the local time on the equator at an equinox, at F10.7 = F10.7A = 150 and Ap = 4: the
// two empirical models of a moderately active Sun (measured ratios printed). And the solar
// cycle: at 400 km the density at F10.7 = 250 is several times that at 70 (the factor that
// lifetimes carry; 16.8 measured).
TEST(Nrlmsise00, AgreesWithHarrisPriesterAtModerateActivity) {
  AtmosphereSpec hp;
  hp.model = AtmosphereModel::kHarrisPriester;
  hp.bulge_exponent = 2.0;
  for (const double h_km : {200.0, 300.0, 400.0, 500.0, 600.0, 800.0}) {
    double msis = 0.0, harris = 0.0;
    constexpr int kHours = 48;
    for (int k = 0; k < kHours; ++k) {
      const double lst = 24.0 * k / kHours;
      MsisInput in;
      in.day_of_year = 80.0;
      in.altitude_km = h_km;
      in.local_solar_time_h = lst;
      in.longitude_deg = 0.0;
      in.ut_s = lst * 3600.0;
      msis += nrlmsise00(in).effective_mass_density / kHours;
      // the bulge's apex at 14 h local time (the Sun's hour angle lagged by 30 deg)
      const double psi = (lst - 14.0) * 15.0 * kDegToRad;
      harris += atmosphereDensity(hp, h_km * 1e3, 0.5 + 0.5 * std::cos(psi)) / kHours;
    }
    std::printf("%4.0f km: NRLMSISE-00 %.3e, Harris-Priester %.3e kg/m^3, ratio %.3f\n", h_km, msis,
                harris, msis / harris);
    // (within 10 % to 400 km, where both rest on the most data; above it Harris-Priester's
    // table thins out more slowly, 0.74 of it at 500 km, 0.44 at 800: its scale heights are
    // fixed, MSIS's exospheric temperature at F10.7 = 150 and Ap = 4 lower)
    EXPECT_LT(std::abs(std::log(msis / harris)), std::log(h_km <= 400.0 ? 1.2 : 2.5)) << h_km;
  }
  MsisInput quiet, active;
  quiet.f107 = quiet.f107a = 70.0;
  active.f107 = active.f107a = 250.0;
  const double ratio =
      nrlmsise00(active).effective_mass_density / nrlmsise00(quiet).effective_mass_density;
  std::printf("400 km: F10.7 = 250 against 70: %.2f times the density\n", ratio);
  EXPECT_GT(ratio, 5.0);
  // (the model's integer day, which the environment makes continuous: the step at midnight)
  MsisInput day, next;
  day.day_of_year = 80.0;
  next.day_of_year = 81.0;
  std::printf("400 km, day 80 to 81: %.2e of the density\n",
              nrlmsise00(next).effective_mass_density / nrlmsise00(day).effective_mass_density - 1);
}

}  // namespace
}  // namespace tethys
