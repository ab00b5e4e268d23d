#pragma once
// Reference frames R(t) of the mission: the attitude [RN] and the rate N_omega_R/N.
#include <optional>
#include <string_view>

#include "marsatt/orbit.hpp"

namespace marsatt {

struct Reference {
  Mat3 dcm_RN = Mat3::Identity();
  Vec3 omega_RN_N = Vec3::Zero();  ///< rad/s, N components
};

/// How the GMO-pointing frame's angular rate is obtained.
enum class RateMethod {
  closed_form,  ///< the analytic expression (default)
  forward,      ///< forward difference of [RcN] (the report's eqs. 18-19)
  central,      ///< central difference of [RcN]
  backward,     ///< backward difference of [RcN] (a slip seen in course solutions)
};
std::string_view rate_method_name(RateMethod m);  ///< "closed_form", "forward", "central", "backward"
std::optional<RateMethod> rate_method_from_name(std::string_view name);

/// How the rate is read off the finite-difference [omega~] = -d[RN]/dt [RN]^T, which is
/// antisymmetric only to the difference's truncation error.
enum class TildeReading {
  antisymmetric,  ///< the axial vector of its antisymmetric part (default)
  vee,            ///< (W32, W13, W21), one element each, as [a~] is written (a slip)
  upper,          ///< (-W23, W13, -W12), the upper off-diagonal (a slip)
  lower,          ///< (W32, -W31, W21), the lower off-diagonal (a slip)
  inertial,       ///< the difference left in N: [omega~]_N = -[RN]^T d[RN]/dt by its elements
                  ///< (W32, W13, W21), N components (a slip); read_tilde reads W as vee
};
std::string_view tilde_reading_name(TildeReading r);  ///< "antisymmetric", "vee", "upper", "lower", "inertial"
std::optional<TildeReading> tilde_reading_from_name(std::string_view name);
/// The vector read off a nearly skew-symmetric W by the given reading.
Vec3 read_tilde(const Mat3& W, TildeReading reading);

/// Sun pointing: b3 (solar panels) to +n2; a constant frame, a 180-degree rotation from N.
Reference sun_reference();
/// Nadir pointing: r1 = -i_r (sensor b1 to Mars), r2 = i_theta.
Reference nadir_reference(const OrbitState& lmo, double lmo_rate_rad_s);
/// [RcN] of GMO pointing from the two positions (r1 = -dr/|dr|, dr = r_GMO - r_LMO).
/// dr_reversed: the report's Task 5 sign, dr = r_LMO - r_GMO (erratum 1): r1 and r2 flip, the
/// frame turns 180 degrees about r3, and the antenna points away from the GMO. A slip to diagnose.
Mat3 gmo_dcm_RN(const Vec3& r_LMO_N, const Vec3& r_GMO_N, bool dr_reversed = false);
/// GMO pointing with the closed-form rate, from both orbit states (the rate is the same for
/// either sign of dr).
Reference gmo_reference(const OrbitState& lmo, const OrbitState& gmo, bool dr_reversed = false);
/// GMO pointing at time t with the chosen rate method (h: the finite-difference step, s).
Reference gmo_reference(const CircularOrbit& lmo, const CircularOrbit& gmo, double t_s,
                        RateMethod method = RateMethod::closed_form, double h_s = 1e-3, bool dr_reversed = false,
                        TildeReading reading = TildeReading::antisymmetric);

}  // namespace marsatt
