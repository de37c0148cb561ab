// The loads that user code applies to a link (controllers, disturbances): what a LoadFunction
// writes (dynamics.hpp) and a link's terms take (eq. 23's Q).
#pragma once

#include "tethys/types.hpp"

namespace tethys {

/// Loads applied by user code (controllers, disturbances), all in the simulation frame P.
struct LinkLoads {
  Vec3 force = Vec3::Zero();        // [N] rigid: force at point_B; tether: at the tip
  Vec3 point_B = Vec3::Zero();      // [m] rigid: point of application, body axes
  Vec3 torque_B = Vec3::Zero();     // [N m] rigid: torque, body axes
  Vec3 distributed = Vec3::Zero();  // [N/m] tether: uniform force per unit length
  void clear() { *this = LinkLoads(); }
};

}  // namespace tethys
