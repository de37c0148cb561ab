// The paper's systems built in C++ (parameters from the paper's "Results and Discussion"; see
// and the headers of scenarios/*.yaml, which say what the paper does not give).
#pragma once

#include "tethys/spec.hpp"

namespace tethys::testing {

/// Three-body STSS: 90 t station, tether (EA 61645 N, 4.9 kg/km, 0.5 % damping), 500 kg
/// subsatellite, 289 km circular orbit.
SystemSpec stss3(double length_m, int modes, FirstLinkMode mode);
/// Two equal 200 kg bodies with a 3 kg/km tether (BICEPS / OEDIPUS).
SystemSpec biceps(double length_m, int modes, FirstLinkMode mode);
/// One free 1000 kg rigid body, principal moments (100, 300, 350) kg m^2 along the orbital
/// frame, pitched by 1 deg, at the given altitude (no tether: N = 1).
SystemSpec loneBody(double altitude_m);
/// loneBody at 700 km on an orbit of eccentricity e and inclination inc [rad] (node 0.5 rad,
/// perigee 1 rad) in J_2's field alone.
SystemSpec loneBodyUnderJ2(double e, double inc);
/// stss3 made a pendulum with an exact potential: a 90 t spherical platform pinned to the
/// orbit, a tether of negligible mass (1e-6 kg/m, no modes, no damping) and a 500 kg spherical
/// tip, all joints at centres of mass, everything starting along the local vertical.
SystemSpec lightTetherPendulum(double length_m);

}  // namespace tethys::testing
