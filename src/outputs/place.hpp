// Where a point of the simulation frame is over the Earth (private to the library): the one
// altitude the outputs, the run's reentry check and its summary use.
#pragma once

#include "tethys/environment.hpp"
#include "tethys/model.hpp"

namespace tethys::detail {

/// The point r_P [m] (P axes) at t [s]: over the WGS-84 ellipsoid (latitude, longitude [rad],
/// altitude [m]) with an environment, whose epoch orients the Earth; without one, the altitude
/// over a sphere of the equatorial radius (|r| - kEarthRadius) and NaN latitude and longitude.
Geodetic placeOf(const Model& model, double t, const Vec3& r_P);

}  // namespace tethys::detail
