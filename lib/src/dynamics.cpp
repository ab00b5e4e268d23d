#include "marsatt/dynamics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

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

std::array<int, 3> nearest_body_axes(const Mat3& axes_B) {
  std::array<int, 3> p = {0, 1, 2};
  std::array<int, 3> best = p;
  double best_score = -1.0;
  do {
    const double score = std::abs(axes_B(p[0], 0)) * std::abs(axes_B(p[1], 1)) * std::abs(axes_B(p[2], 2));
    if (score > best_score) {
      best_score = score;
      best = p;
    }
  } while (std::next_permutation(p.begin(), p.end()));
  return best;
}

PrincipalAxes principal_axes(const Mat3& inertia_B) {
  if (inertia_B.isDiagonal(0.0)) return {inertia_B.diagonal(), Mat3::Identity()};
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_B);
  const std::array<int, 3> axis = nearest_body_axes(eig.eigenvectors());
  PrincipalAxes a;
  for (int i = 0; i < 3; ++i) {
    const int k = axis[static_cast<std::size_t>(i)];
    a.moments[k] = eig.eigenvalues()[i];
    a.axes_B.col(k) = eig.eigenvectors().col(i);
    if (a.axes_B(k, k) < 0.0) a.axes_B.col(k) = -a.axes_B.col(k);
  }
  return a;
}

Mat3 capstone_inertia() { return Vec3(10.0, 5.0, 7.5).asDiagonal(); }

State capstone_initial_state() {
  return make_state(Vec3(0.3, -0.4, 0.5),
                    Vec3(deg_to_rad(1.0), deg_to_rad(1.75), deg_to_rad(-2.2)));
}

}  // namespace marsatt
