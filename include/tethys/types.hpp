// Basic types and physical constants shared by the whole library.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tethys {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;  // fields over a basis, per row of x y z
using MatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kEarthMu = 3.986004418e14;  // [m^3/s^2]
inline constexpr double kEarthRadius = 6378137.0;   // [m] equatorial radius (WGS-84)

/// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

}  // namespace tethys
