#pragma once
// The rigid-body + MRP equations of motion, written once for every integrator.
#include <array>

#include "marsatt/equations.hpp"

namespace marsatt {

/// Rigid body with inertia [I] (B frame, kg m^2). Allocation-free, pure.
class RigidBody {
 public:
  explicit RigidBody(const Mat3& inertia_B);

  const Mat3& inertia() const { return inertia_; }

  /// x_dot for x = [sigma_BN; omega_BN_B] and a body torque u_B [N m]:
  ///   sigma_dot = 1/4 B(sigma) omega,   [I] omega_dot = -omega x [I] omega + u.
  State derivative(const State& x, const Vec3& u_B) const {
    return eq::rigid_body_rate<double>(inertia_, inertia_inv_, diagonal_, x, u_B);
  }
  const Mat3& inertia_inv() const { return inertia_inv_; }
  /// Whether [I] and [I]^-1 are diagonal (the body axes are principal axes).
  bool diagonal() const { return diagonal_; }

  /// d(x_dot)/dx with u held (for implicit integrators).
  Mat6 jacobian(const State& x) const;

  Vec3 momentum_B(const State& x) const { return inertia_ * x.tail<3>(); }
  Vec3 momentum_N(const State& x) const;
  double kinetic_energy(const State& x) const {
    return 0.5 * x.tail<3>().dot(inertia_ * x.tail<3>());
  }

 private:
  Mat3 inertia_;
  Mat3 inertia_inv_;
  bool diagonal_;  // [I] (and so [I]^-1) is diagonal: the body axes are principal axes
};

/// For each column of axes_B (unit vectors in B components, e.g. principal axes), the body axis it
/// is nearest: the permutation p that makes prod_i |axes_B(p[i], i)| largest (the first such one).
std::array<int, 3> nearest_body_axes(const Mat3& axes_B);

/// The principal moments of [I] and their axes, in the body axes' order: moments[k] is the moment
/// about axes_B.col(k), the principal axis nearest b_k, signed so that axes_B(k, k) > 0. A diagonal
/// [I] gives (I11, I22, I33) about b1, b2, b3, and so does a vanishing product of inertia (not the
/// eigen solver's ascending order).
struct PrincipalAxes {
  Vec3 moments;  ///< kg m^2
  Mat3 axes_B;   ///< column k: the axis of moments[k]
};
PrincipalAxes principal_axes(const Mat3& inertia_B);

/// The capstone's inertia diag(10, 5, 7.5) kg m^2.
Mat3 capstone_inertia();
/// The capstone's initial state: sigma_BN = (0.3, -0.4, 0.5), omega = (1, 1.75, -2.2) deg/s.
State capstone_initial_state();

}  // namespace marsatt
