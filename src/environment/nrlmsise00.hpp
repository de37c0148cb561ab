// NRLMSISE-00, the empirical model of the neutral atmosphere from the ground to the exosphere
// (docs/theory.md 11.4, T 86): Picone, Hedin, Drob and Aikin, J. Geophys. Res. 107(A12), 1468,
// 2002, as NRL's Fortran distribution defines it, with every switch on (the model's standard
// configuration).
#pragma once

#include <array>

namespace tethys {

/// The inputs of one evaluation, in the model's own units.
struct MsisInput {
  double day_of_year = 1.0;       // 1 .. 366 (the model's day number; fractional: see T 86)
  double ut_s = 0.0;              // [s] seconds of the day (UT)
  double altitude_km = 400.0;     // [km] geodetic height
  double latitude_deg = 0.0;      // [deg] geodetic
  double longitude_deg = 0.0;     // [deg] east
  double local_solar_time_h = 0;  // [h] apparent local solar time (ut_s / 3600 + lon / 15)
  double f107a = 150.0;           // [sfu] 81-day mean of F10.7, centred on the day
  double f107 = 150.0;            // [sfu] F10.7 of the day before
  double ap = 4.0;                // daily Ap
  /// The 3-hour history instead of the daily Ap (the model's switch 9 = -1): daily Ap, the 3-h
  /// ap now and 3, 6 and 9 h before, the means of the eight 3-h values 12-33 h and 36-57 h
  /// before. Empty (false): the daily ap above.
  bool use_ap_history = false;
  std::array<double, 7> ap_history{};
};

/// What it returns: number densities [m^-3], the total mass density [kg/m^3] without the
/// anomalous oxygen (the model's GTD7) and with it (GTD7D, the one drag sees), and the
/// exospheric and local temperatures [K].
struct MsisOutput {
  double he = 0, o = 0, n2 = 0, o2 = 0, ar = 0, h = 0, n = 0, anomalous_o = 0;  // [m^-3]
  double mass_density = 0.0;            // [kg/m^3] GTD7's total
  double effective_mass_density = 0.0;  // [kg/m^3] GTD7D's: with the anomalous oxygen
  double exospheric_temperature = 0.0;  // [K]
  double temperature = 0.0;             // [K] at the altitude
};

MsisOutput nrlmsise00(const MsisInput& in);

namespace msis {

/// The model's coefficients (nrlmsise00_coefficients.cpp), by the names of its block data.
struct Coefficients {
  const double* pt;       // temperature [150]
  const double* pd[9];    // He, O, N2, TLB, O2, Ar, H, N, hot O [150 each]
  const double* ps;       // the lower boundary's temperature gradient [150]
  const double* pdl[2];   // turbopause and chemistry [25 each]
  const double* ptm;      // the lower boundary [10]
  const double* pdm[8];   // the species' mixing [10 each]
  const double* ptl[4];   // the lower thermosphere's node temperatures [100 each]
  const double* pma[10];  // the middle atmosphere's [100 each]
  const double* pavgm;    // the middle atmosphere's averages [10]
};
const Coefficients& coefficients();

}  // namespace msis
}  // namespace tethys
