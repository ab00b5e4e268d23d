#include "marsatt/dynamics.hpp"

#include "marsatt/kinematics.hpp"

namespace marsatt {

RigidBody::RigidBody(const Mat3& inertia_B)
    : inertia_(inertia_B),
      inertia_inv_(inertia_B.inverse()),
      diagonal_(inertia_B.isDiagonal(0.0) && inertia_inv_.isDiagonal(0.0)) {}

Mat6 RigidBody::jacobian(const State& x) const {
  const Vec3 s = x.head<3>();
  const Vec3 w = x.tail<3>();
  Mat6 j = Mat6::Zero();
  // d/dsigma of 1/4 [(1 - s.s) w + 2 s x w + 2 (s.w) s]
  j.block<3, 3>(0, 0) =
      0.25 * (-2.0 * w * s.transpose() - 2.0 * tilde(w) + 2.0 * s.dot(w) * Mat3::Identity() +
              2.0 * s * w.transpose());
  j.block<3, 3>(0, 3) = 0.25 * mrp_B(s);
  // d/domega of I^-1 (u - w x I w) = I^-1 ( -tilde(w) I + tilde(I w) )
  j.block<3, 3>(3, 3) = inertia_inv_ * (tilde(inertia_ * w) - tilde(w) * inertia_);
  return j;
}

Vec3 RigidBody::momentum_N(const State& x) const {
  return mrp_to_dcm(x.head<3>()).transpose() * momentum_B(x);
}

Mat3 capstone_inertia() { return Vec3(10.0, 5.0, 7.5).asDiagonal(); }

State capstone_initial_state() {
  return make_state(Vec3(0.3, -0.4, 0.5),
                    Vec3(deg_to_rad(1.0), deg_to_rad(1.75), deg_to_rad(-2.2)));
}

}  // namespace marsatt
