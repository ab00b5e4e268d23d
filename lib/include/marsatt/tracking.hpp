#pragma once
// Attitude tracking errors of the body B relative to a reference R (eqs. 20-22).
#include "marsatt/equations.hpp"
#include "marsatt/reference.hpp"

namespace marsatt {

/// sigma_BR (short set, |sigma_BR| <= 1) and omega_BR_B (rad/s, B components).
using TrackingError = eq::TrackingErrorT<double>;

TrackingError tracking_error(const Vec3& sigma_BN, const Vec3& omega_BN_B, const Reference& ref);
/// The same from [BN] when the caller already has it.
TrackingError tracking_error_from_dcm(const Mat3& dcm_BN, const Vec3& omega_BN_B, const Reference& ref);

}  // namespace marsatt
