#include "marsatt/tracking.hpp"

#include "marsatt/kinematics.hpp"

namespace marsatt {

TrackingError tracking_error_from_dcm(const Mat3& dcm_BN, const Vec3& omega_BN_B, const Reference& ref) {
  return {dcm_to_mrp(dcm_BN * ref.dcm_RN.transpose()), omega_BN_B - dcm_BN * ref.omega_RN_N};
}

TrackingError tracking_error(const Vec3& sigma_BN, const Vec3& omega_BN_B, const Reference& ref) {
  return tracking_error_from_dcm(mrp_to_dcm(sigma_BN), omega_BN_B, ref);
}

}  // namespace marsatt
