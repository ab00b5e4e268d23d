#pragma once
// The Lie-Poisson splitting's pieces, for any number type (private: splitting.cpp and the
// sensitivities share them).
#include <array>
#include <cmath>

#include "marsatt/equations.hpp"

namespace marsatt::split {

using eq::choose;
using eq::Vec3T;
using eq::Vec4T;
using std::cos;
using std::sin;

/// MRP -> quaternion (beta0 scalar first): no square root.
template <class T>
Vec4T<T> quat_of_mrp(const Vec3T<T>& s) {
  const T s2 = s.squaredNorm(), d = 1.0 / (1.0 + s2);
  return Vec4T<T>((1.0 - s2) * d, 2.0 * s[0] * d, 2.0 * s[1] * d, 2.0 * s[2] * d);
}

/// The short MRP set of a quaternion: no square root.
template <class T>
Vec3T<T> short_mrp_of_quat(const Vec4T<T>& q) {
  const auto negative = q[0] < 0.0;
  const double sign = negative ? -1.0 : 1.0;  // a mask of double or Dual: a branch on bool
  return (sign / (1.0 + sign * q[0])) * q.template tail<3>();
}

/// beta(FN) of [FN] = [FB][BN] from a = beta(FB), b = beta(BN) (Schaub & Junkins' product).
template <class T>
Vec4T<T> compose(const Vec4T<T>& a, const Vec4T<T>& b) {
  Vec4T<T> r;
  r[0] = a[0] * b[0] - a.template tail<3>().dot(b.template tail<3>());
  r.template tail<3>() = a[0] * b.template tail<3>() + b[0] * a.template tail<3>() -
                         a.template tail<3>().cross(b.template tail<3>());
  return r;
}

/// The exact flow of H_i = Pi_i^2 / (2 I_i) for time h: the body frame turns about principal
/// axis i by phi = h Pi_i / I_i, so Pi <- M_i(phi) Pi and [PN] <- M_i(phi) [PN] (M_i the
/// elementary rotation DCM), the quaternion by beta_i(phi) = (cos phi/2, sin phi/2 e_i).
template <class T>
void rotate(int i, double h, const Vec3T<T>& moments, Vec3T<T>& Pi, Vec4T<T>& q) {
  const T half = 0.5 * h * Pi[i] / moments[i];
  const T sh = sin(half), ch = cos(half);
  const T s = 2.0 * sh * ch, c = 1.0 - 2.0 * sh * sh;  // sin, cos of the full angle
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  const T pj = Pi[j], pk = Pi[k];
  Pi[j] = c * pj + s * pk;
  Pi[k] = -s * pj + c * pk;
  const T q0 = q[0], qi = q[1 + i], qj = q[1 + j], qk = q[1 + k];
  q[0] = ch * q0 - sh * qi;
  q[1 + i] = ch * qi + sh * q0;
  q[1 + j] = ch * qj + sh * qk;
  q[1 + k] = ch * qk - sh * qj;
}

/// The symmetric Strang step of the free body: A_a(h/2) A_b(h/2) A_c(h) A_b(h/2) A_a(h/2).
template <class T>
void strang(const std::array<int, 3>& ax, double h, const Vec3T<T>& moments, Vec3T<T>& Pi, Vec4T<T>& q) {
  rotate<T>(ax[0], 0.5 * h, moments, Pi, q);
  rotate<T>(ax[1], 0.5 * h, moments, Pi, q);
  rotate<T>(ax[2], h, moments, Pi, q);
  rotate<T>(ax[1], 0.5 * h, moments, Pi, q);
  rotate<T>(ax[0], 0.5 * h, moments, Pi, q);
}

/// The Yoshida triple jump's weights (gamma1 + gamma2 + gamma1 = 1, symmetric, order 4).
struct TripleJump {
  double g1, g2;
};
inline TripleJump triple_jump() {
  const double cbrt2 = std::cbrt(2.0);
  return {1.0 / (2.0 - cbrt2), -cbrt2 / (2.0 - cbrt2)};
}

}  // namespace marsatt::split
