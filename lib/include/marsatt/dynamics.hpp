#pragma once
// The rigid-body + MRP equations of motion, written once for every integrator.
#include "marsatt/types.hpp"

namespace marsatt {

/// Rigid body with inertia [I] (B frame, kg m^2). Allocation-free, pure.
class RigidBody {
 public:
  explicit RigidBody(const Mat3& inertia_B);

  const Mat3& inertia() const { return inertia_; }

  /// x_dot for x = [sigma_BN; omega_BN_B] and a body torque u_B [N m]:
  ///   sigma_dot = 1/4 B(sigma) omega,   [I] omega_dot = -omega x [I] omega + u.
  State derivative(const State& x, const Vec3& u_B) const {
    const Vec3 s = x.head<3>();
    const Vec3 w = x.tail<3>();
    State xdot;
    xdot.head<3>() = 0.25 * ((1.0 - s.squaredNorm()) * w + 2.0 * s.cross(w) + 2.0 * s.dot(w) * s);
    if (diagonal_) {
      // Principal axes: the products with the zero off-diagonal entries dropped. The same
      // entries of [I] and [I]^-1 as the full products, so the same bits (up to the sign of 0).
      const Vec3 Iw = inertia_.diagonal().cwiseProduct(w);
      xdot.tail<3>() = inertia_inv_.diagonal().cwiseProduct(u_B - w.cross(Iw));
    } else {
      xdot.tail<3>() = inertia_inv_ * (u_B - w.cross(inertia_ * w));
    }
    return xdot;
  }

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

/// The capstone's inertia diag(10, 5, 7.5) kg m^2.
Mat3 capstone_inertia();
/// The capstone's initial state: sigma_BN = (0.3, -0.4, 0.5), omega = (1, 1.75, -2.2) deg/s.
State capstone_initial_state();

}  // namespace marsatt
