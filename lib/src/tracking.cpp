#include "marsatt/tracking.hpp"

#include "marsatt/kinematics.hpp"

namespace marsatt {

TrackingError tracking_error_from_dcm(const Mat3& dcm_BN, const Vec3& omega_BN_B, const Reference& ref) {
  return eq::tracking_error_from_dcm<double>(dcm_BN, omega_BN_B, ref);
}

TrackingError tracking_error(const Vec3& sigma_BN, const Vec3& omega_BN_B, const Reference& ref) {
  return tracking_error_from_dcm(mrp_to_dcm(sigma_BN), omega_BN_B, ref);
}

}  // namespace marsatt
