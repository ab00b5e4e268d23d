#pragma once
// Fixed-size Eigen types shared by the whole library.
#include <Eigen/Dense>

namespace marsatt {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec4 = Eigen::Vector4d;
/// The propagated state [sigma_BN; omega_BN_B] (MRP, rad/s).
using State = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

inline Vec3 sigma_of(const State& x) { return x.head<3>(); }
inline Vec3 omega_of(const State& x) { return x.tail<3>(); }
inline State make_state(const Vec3& sigma_BN, const Vec3& omega_BN_B) {
  State x;
  x << sigma_BN, omega_BN_B;
  return x;
}

}  // namespace marsatt
