#pragma once
// The exact torque-free motion of a rigid body (Euler-Poinsot): the angular velocity by Jacobi
// elliptic functions, the attitude by the precession angle about the angular momentum, written
// with the incomplete elliptic integral of the third kind.
#include "marsatt/types.hpp"

namespace marsatt {

class EulerPoinsot {
 public:
  /// Any symmetric positive definite inertia with three distinct principal moments, any
  /// initial state off the separatrix. Throws std::invalid_argument otherwise.
  EulerPoinsot(const Mat3& inertia_B, const State& x0);

  /// The exact state [sigma_BN (short set); omega_BN_B] at t.
  State state(double t) const;
  Vec3 omega_B(double t) const;
  Mat3 dcm_BN(double t) const;

  double modulus_squared() const { return k_ * k_; }  ///< k^2 of sn, cn, dn
  double omega_period_s() const;                       ///< period of omega: 4K / |lambda|
  bool circles_max_axis() const { return circles_max_; }
  double energy() const { return T_; }
  double momentum() const { return H_; }

 private:
  Vec3 omega_P(double u) const;  // principal-frame rate at elliptic argument u
  Mat3 dcm_BN(double t, const Vec3& omega_P_t) const;  // with omega_P at t already evaluated

  Mat3 V_;              // [BP]: principal axes as columns, det +1
  Vec3 I_;              // principal moments
  int a_, b_, c_;       // circled axis, sn axis (middle moment), cn axis
  int x_, y_;           // the other two axes, (x, y, a) right-handed
  bool circles_max_;
  double T_, H_;
  double A_, B_, C_, k_, lambda_, u0_, sign_a_;
  double psi_rate_, psi_coeff_, n_;  // psi = psi_rate t + psi_coeff [Pi(n; am u) - Pi(n; am u0)]
  double K_, Pi_complete_;
  Mat3 dcm_HN_;      // inertial -> angular-momentum frame (h3 along H)
  Mat3 dcm_BBp_;     // [BB'] = [BP][PB']: body from the permuted principal frame (x, y, a)
  double Pi_at_u0_;  // Pi(n; am(u0), k), the precession integral's lower limit
  Mat3 nutation_spin(const Vec3& h) const;  // M3(phi) M1(theta) from h in principal axes
  double amplitude(double u) const;
  double Pi_of_amplitude(double phi) const;
};

}  // namespace marsatt
