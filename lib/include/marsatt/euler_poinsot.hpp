#pragma once
// The exact torque-free motion of a rigid body (Euler-Poinsot), for every state of every body:
//  - a triaxial body: the angular velocity by Jacobi elliptic functions, the attitude by the
//    precession angle about the angular momentum (an incomplete elliptic integral of the third
//    kind), with every invariant formed without cancellation and the modulus carried as the
//    pair (k^2, k'^2), so that it stays accurate near a pure spin (k -> 0) and near the
//    separatrix (k -> 1); on the separatrix itself (k = 1) the hyperbolic limit;
//  - an axisymmetric body (two equal moments) and a spherical one: the symmetric top, a
//    rotation about the symmetry axis composed with a precession about H;
//  - a body at rest and a pure spin about a principal axis: the constant rotation.
#include <limits>

#include "marsatt/types.hpp"

namespace marsatt {

class EulerPoinsot {
 public:
  enum class Kind {
    constant_rotation,  ///< omega constant: at rest, or a spin about a principal axis
    symmetric_top,      ///< two (or three) equal principal moments
    elliptic,           ///< three distinct moments, 0 <= k < 1
    separatrix,         ///< three distinct moments, H^2 / 2T equal to the middle moment: k = 1
  };

  /// Any symmetric positive definite inertia and any finite initial state. Throws
  /// std::invalid_argument only for a non-finite input or an inertia that is not positive definite.
  EulerPoinsot(const Mat3& inertia_B, const State& x0);

  /// The exact state [sigma_BN (short set); omega_BN_B] at t.
  State state(double t) const;
  Vec3 omega_B(double t) const;
  Mat3 dcm_BN(double t) const;

  Kind kind() const { return kind_; }
  double modulus_squared() const { return m_; }  ///< k^2 of sn, cn, dn (0 for the closed forms)
  /// The period of omega in the body frame: 4K / |lambda| (elliptic), 2 pi / |omega_r| (top);
  /// infinite on the separatrix and for a constant rotation.
  double omega_period_s() const;
  bool circles_max_axis() const { return circles_max_; }
  double energy() const { return T_; }
  double momentum() const { return H_; }

 private:
  // The closed forms: [BN](t) = M(s_B, omega_r t) [BN](0) M(h_N, omega_p t), M(e, a) the DCM of
  // a turn by a about e; omega_B(t) = omega_r s_B + M(s_B, omega_r t) w_p_B0.
  void init_closed_form(const Vec3& s_B, double omega_r, const Vec3& w_p_B0, const Mat3& dcm_BN0);
  Vec3 omega_P(double t) const;  // principal-frame rate at t
  // sn, cn, dn at t, and the quarter period and offset of u0 + lambda t
  void jacobi_at(double t, double& sn, double& cn, double& dn, long long* quarter = nullptr, double* offset = nullptr) const;
  Mat3 dcm_BN(double t, const Vec3& omega_P_t) const;  // with omega_P at t already evaluated
  Mat3 nutation_spin(const Vec3& h) const;  // M3(phi) M1(theta) from h in principal axes
  double Pi_at(double t) const;  // Pi(n; am(u0 + lambda t), k), continuous in t

  Kind kind_ = Kind::elliptic;
  double T_ = 0.0, H_ = 0.0;
  double m_ = 0.0;  // k^2
  bool circles_max_ = false;

  // closed forms
  Vec3 s_B_ = Vec3::UnitZ(), w_p_B0_ = Vec3::Zero(), h_N_ = Vec3::UnitZ();
  double omega_r_ = 0.0, omega_p_ = 0.0;
  Mat3 dcm_BN0_ = Mat3::Identity();

  // the elliptic solution
  Mat3 V_ = Mat3::Identity();  // [BP]: principal axes as columns, det +1
  Vec3 I_ = Vec3::Ones();      // principal moments, ascending
  int a_ = 0, b_ = 1, c_ = 2;  // circled axis, sn axis (middle moment), cn axis
  int x_ = 1, y_ = 2;          // the other two axes, (x, y, a) right-handed
  double m1_ = 1.0;            // k'^2 = 1 - k^2, formed on its own (0 on the separatrix)
  double A_ = 0.0, B_ = 0.0, C_ = 0.0, lambda_ = 0.0, sign_a_ = 1.0, sign_c_ = 1.0;
  long long q0_ = 0;  // u0 = q0 K + r0: the quarter period nearest u0 and the offset from it
  double r0_ = 0.0;
  double K_ = std::numeric_limits<double>::infinity();  // K(k); infinite for k = 1
  double psi_rate_ = 0.0, psi_coeff_ = 0.0, n_ = 0.0;   // psi = psi_rate t + psi_coeff [Pi(u) - Pi(u0)]
  double Pi_complete_ = 0.0, Pi_at_u0_ = 0.0;
  Vec3 w0_P_ = Vec3::Zero();       // the initial principal-frame rate
  double sn0_ = 0.0, dn0_ = 1.0;   // sn(u0), dn(u0)
  Mat3 dcm_HN_ = Mat3::Identity();   // inertial -> angular-momentum frame (h3 along H)
  Mat3 dcm_BBp_ = Mat3::Identity();  // [BB'] = [BP][PB']: body from the permuted principal frame (x, y, a)
};

/// sn, cn, dn of u for the parameter m = k^2 given with its complement m1 = 1 - m (each formed
/// without cancellation by the caller): the arithmetic-geometric mean (Abramowitz & Stegun
/// 16.4), dn = sqrt(m1 + m cn^2); m1 = 0 gives tanh, sech, sech. Exposed for its tests.
void jacobi_sn_cn_dn(double u, double m, double m1, double& sn, double& cn, double& dn);

}  // namespace marsatt
