#pragma once
// The equations that depend on the state or the parameters, written once for any number type T:
// double (every run), Dual<N> (exact derivatives, sensitivity.hpp), and SIMD lanes later. The
// reference frames depend on t alone and stay double.
//
// Rules that keep them lane-friendly: no branch on a T, only choose(mask, then, else) (a branch
// for double and Dual, a blend of both sides for a lane type); comparisons of T give its mask.
// With T = double every function performs the operations of the double API (kinematics.hpp,
// dynamics.hpp, tracking.hpp, control.hpp) in the same order: that API is these templates.
#include <cmath>

#include "marsatt/reference.hpp"
#include "marsatt/types.hpp"

namespace marsatt::eq {

template <class T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <class T>
using Vec4T = Eigen::Matrix<T, 4, 1>;
template <class T>
using Mat3T = Eigen::Matrix<T, 3, 3>;
/// [sigma_BN; omega_BN_B]
template <class T>
using StateT = Eigen::Matrix<T, 6, 1>;

using std::atan;
using std::sqrt;

/// then_() if the mask holds, else else_(). For double and Dual a branch, so only one side runs.
template <class F, class G>
auto choose(bool mask, const F& then_, const G& else_) -> decltype(then_()) {
  return mask ? then_() : else_();
}

template <class T>
Mat3T<T> tilde(const Vec3T<T>& a) {
  Mat3T<T> m;
  m << T(0.0), -a.z(), a.y(),  //
      a.z(), T(0.0), -a.x(),   //
      -a.y(), a.x(), T(0.0);
  return m;
}

/// MRP -> DCM (eq. 21), entry by entry.
template <class T>
Mat3T<T> mrp_to_dcm(const Vec3T<T>& s) {
  const T s1 = s[0], s2 = s[1], s3 = s[2];
  const T q = s.squaredNorm();
  const T d = 1.0 - q;
  const T d2 = d * d;
  const T k = 1.0 / ((1.0 + q) * (1.0 + q));
  Mat3T<T> c;
  c << 4.0 * (s1 * s1 - s2 * s2 - s3 * s3) + d2, 8.0 * s1 * s2 + 4.0 * s3 * d, 8.0 * s1 * s3 - 4.0 * s2 * d,  //
      8.0 * s2 * s1 - 4.0 * s3 * d, 4.0 * (-s1 * s1 + s2 * s2 - s3 * s3) + d2, 8.0 * s2 * s3 + 4.0 * s1 * d,  //
      8.0 * s3 * s1 + 4.0 * s2 * d, 8.0 * s3 * s2 - 4.0 * s1 * d, 4.0 * (-s1 * s1 - s2 * s2 + s3 * s3) + d2;
  return k * c;
}

/// DCM -> quaternion by Shepperd's method (eqs. 23-24), beta0 >= 0. The largest of the four
/// squares is found by masks (the first largest, as Eigen's maxCoeff), one square root taken,
/// and each parameter chosen from its candidates: no branch on the values.
template <class T>
Vec4T<T> dcm_to_quat(const Mat3T<T>& c) {
  const T tr = c.trace();
  const Vec4T<T> b2(0.25 * (1.0 + tr), 0.25 * (1.0 + 2.0 * c(0, 0) - tr), 0.25 * (1.0 + 2.0 * c(1, 1) - tr),
                    0.25 * (1.0 + 2.0 * c(2, 2) - tr));
  const auto t1 = b2[1] > b2[0];
  const T m1 = choose(t1, [&] { return b2[1]; }, [&] { return b2[0]; });
  const auto t2 = b2[2] > m1;
  const T m2 = choose(t2, [&] { return b2[2]; }, [&] { return m1; });
  const auto t3 = b2[3] > m2;
  const T largest = choose(t3, [&] { return b2[3]; }, [&] { return m2; });
  const auto is3 = t3, is2 = t2 && !t3, is1 = t1 && !t2 && !t3, is0 = !(t1 || t2 || t3);
  // Eq. 24, the products of pairs of parameters.
  const T p01 = 0.25 * (c(1, 2) - c(2, 1));
  const T p02 = 0.25 * (c(2, 0) - c(0, 2));
  const T p03 = 0.25 * (c(0, 1) - c(1, 0));
  const T p12 = 0.25 * (c(0, 1) + c(1, 0));
  const T p31 = 0.25 * (c(2, 0) + c(0, 2));
  const T p23 = 0.25 * (c(1, 2) + c(2, 1));
  const T r = sqrt(largest);
  // Parameter j: the root itself when it is the largest, else its product with the largest / root.
  auto param = [&](auto is_j, auto if0, auto if1, auto if2, auto if3) {
    return choose(
        is_j, [&] { return r; },
        [&] {
          return choose(
                     is0, [&] { return if0; },
                     [&] {
                       return choose(
                           is1, [&] { return if1; },
                           [&] { return choose(is2, [&] { return if2; }, [&] { return if3; }); });
                     }) /
                 r;
        });
  };
  Vec4T<T> b(param(is0, r, p01, p02, p03), param(is1, p01, r, p12, p31), param(is2, p02, p12, r, p23),
             param(is3, p03, p31, p23, r));
  return choose(b[0] < 0.0, [&] { return Vec4T<T>(-b); }, [&] { return b; });  // the short way round
}

/// Quaternion -> MRP (eq. 25), the short set.
template <class T>
Vec3T<T> quat_to_mrp(const Vec4T<T>& beta) {
  const Vec4T<T> b = choose(beta[0] < 0.0, [&] { return Vec4T<T>(-beta); }, [&] { return beta; });
  return b.template tail<3>() / (1.0 + b[0]);
}

template <class T>
Vec3T<T> dcm_to_mrp(const Mat3T<T>& dcm) {
  return quat_to_mrp<T>(dcm_to_quat<T>(dcm));
}

/// The shadow set -sigma/|sigma|^2 (the same attitude).
template <class T>
Vec3T<T> mrp_shadow(const Vec3T<T>& s) {
  return -s / s.squaredNorm();
}

/// Whether sigma is beyond the short set (|sigma| > 1): the switch after a step.
template <class T>
auto beyond_short_set(const Vec3T<T>& s) {
  return s.squaredNorm() > 1.0;
}

/// The short set: sigma if |sigma| <= 1, else its shadow.
template <class T>
Vec3T<T> mrp_short(const Vec3T<T>& s) {
  return choose(beyond_short_set<T>(s), [&] { return mrp_shadow<T>(s); }, [&] { return s; });
}

/// The set a run starts from (kinematics.hpp: mrp_start_set).
template <class T>
Vec3T<T> mrp_start_set(const Vec3T<T>& s, const Vec3T<T>& omega) {
  const T q = s.squaredNorm();
  // + 0.0: no negative zeros from the sign change (they would print as -0)
  return choose(
      q > 1.0, [&] { return Vec3T<T>(mrp_shadow<T>(s) + Vec3T<T>::Zero()); },
      [&] {
        return choose(
            q == 1.0 && s.dot(omega) > 0.0, [&] { return Vec3T<T>(-s + Vec3T<T>::Zero()); }, [&] { return s; });
      });
}

/// Principal rotation angle of the attitude sigma, in [0, pi] (rad).
template <class T>
T mrp_principal_angle(const Vec3T<T>& s) {
  return 4.0 * atan(mrp_short<T>(s).norm());
}

/// The MRP kinematics sigma_dot = 1/4 B(sigma) omega, B = (1 - |sigma|^2) I + 2 [sigma~] + 2 sigma sigma^T
/// (either set: the shadow set obeys the same equation).
template <class T>
Vec3T<T> mrp_rate(const Vec3T<T>& s, const Vec3T<T>& w) {
  return 0.25 * ((1.0 - s.squaredNorm()) * w + 2.0 * s.cross(w) + 2.0 * s.dot(w) * s);
}

/// The rigid body + MRP kinematics: x_dot for x = [sigma_BN; omega_BN_B] and a body torque u_B:
///   sigma_dot = 1/4 B(sigma) omega,   [I] omega_dot = -omega x [I] omega + u.
/// diagonal: [I] and [I]^-1 are diagonal, so the products with their zero entries are dropped
/// (the same bits up to the sign of 0).
template <class T>
StateT<T> rigid_body_rate(const Mat3T<T>& inertia, const Mat3T<T>& inertia_inv, bool diagonal, const StateT<T>& x,
                          const Vec3T<T>& u_B) {
  const Vec3T<T> s = x.template head<3>();
  const Vec3T<T> w = x.template tail<3>();
  StateT<T> xdot;
  xdot.template head<3>() = mrp_rate<T>(s, w);
  if (diagonal) {  // a property of the body, not of the state
    const Vec3T<T> Iw = inertia.diagonal().cwiseProduct(w);
    xdot.template tail<3>() = inertia_inv.diagonal().cwiseProduct(u_B - w.cross(Iw));
  } else {
    xdot.template tail<3>() = inertia_inv * (u_B - w.cross(inertia * w));
  }
  return xdot;
}

/// The attitude tracking error of B relative to a reference R (eqs. 20-22).
template <class T>
struct TrackingErrorT {
  Vec3T<T> sigma_BR;    ///< short set, |sigma_BR| <= 1
  Vec3T<T> omega_BR_B;  ///< rad/s, B components
};

/// The tracking error from [BN] (made once per control instant) and omega_BN_B.
template <class T>
TrackingErrorT<T> tracking_error_from_dcm(const Mat3T<T>& dcm_BN, const Vec3T<T>& omega_BN_B, const Reference& ref) {
  return {dcm_to_mrp<T>(dcm_BN * ref.dcm_RN.transpose()), omega_BN_B - dcm_BN * ref.omega_RN_N};
}

/// The PD law u = -K sigma_BR - P omega_BR_B.
template <class T>
Vec3T<T> pd_torque(const T& K, const T& P, const TrackingErrorT<T>& e) {
  return -K * e.sigma_BR - P * e.omega_BR_B;
}

}  // namespace marsatt::eq
