#pragma once
// An independent truth of the torque-free rigid body, for tests and studies: RK4 in long double
// on the quaternion, sharing no code with marsatt (not its MRP kinematics, not its right-hand
// side, not its integrators). Only Eigen's Vector3d/State types cross the boundary.
#include <algorithm>
#include <cmath>

#include "marsatt/types.hpp"

namespace marsatt::test {

/// An independent truth of the torque-free body with principal moments `moments` (body axes):
/// RK4 in long double (64-bit mantissa) on the quaternion beta(BN) and omega_BN_B, with
/// `per_second` steps a second. It shares no code with marsatt (not its MRP kinematics, not its
/// right-hand side). At 128 steps a second its truncation error over 6500 s is about 2e-15 rad
/// (measured: 64 and 128 differ by 2.5e-14, RK4 gains 16x per halving) and its rounding,
/// 1e-19 a step, stays below 1e-15. Returns beta (scalar first, normalised) and omega.
struct LongDoubleTruth {
  long double beta[4], omega[3];
};
inline LongDoubleTruth torque_free_truth(const Vec3& moments, const State& x0, double t_end, int per_second = 128) {
  using R = long double;
  struct S {
    R q[4], w[3];
  };
  const R I[3] = {moments[0], moments[1], moments[2]};
  auto f = [&](const S& s) {
    S d;
    const R* w = s.w;
    const R* q = s.q;
    d.w[0] = (I[1] - I[2]) * w[1] * w[2] / I[0];
    d.w[1] = (I[2] - I[0]) * w[2] * w[0] / I[1];
    d.w[2] = (I[0] - I[1]) * w[0] * w[1] / I[2];
    d.q[0] = -0.5L * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
    d.q[1] = 0.5L * (q[0] * w[0] - q[3] * w[1] + q[2] * w[2]);
    d.q[2] = 0.5L * (q[3] * w[0] + q[0] * w[1] - q[1] * w[2]);
    d.q[3] = 0.5L * (-q[2] * w[0] + q[1] * w[1] + q[0] * w[2]);
    return d;
  };
  auto axpy = [](const S& a, R h, const S& b) {
    S r;
    for (int i = 0; i < 4; ++i) r.q[i] = a.q[i] + h * b.q[i];
    for (int i = 0; i < 3; ++i) r.w[i] = a.w[i] + h * b.w[i];
    return r;
  };
  S x;
  const R s1 = x0[0], s2 = x0[1], s3 = x0[2], ss = s1 * s1 + s2 * s2 + s3 * s3;
  x.q[0] = (1 - ss) / (1 + ss);
  x.q[1] = 2 * s1 / (1 + ss);
  x.q[2] = 2 * s2 / (1 + ss);
  x.q[3] = 2 * s3 / (1 + ss);
  for (int i = 0; i < 3; ++i) x.w[i] = x0[3 + i];
  const long n = std::lround(t_end * per_second);
  const R h = 1.0L / per_second;
  for (long k = 0; k < n; ++k) {
    const S k1 = f(x), k2 = f(axpy(x, h / 2, k1)), k3 = f(axpy(x, h / 2, k2)), k4 = f(axpy(x, h, k3));
    for (int i = 0; i < 4; ++i) x.q[i] += h / 6 * (k1.q[i] + 2 * k2.q[i] + 2 * k3.q[i] + k4.q[i]);
    for (int i = 0; i < 3; ++i) x.w[i] += h / 6 * (k1.w[i] + 2 * k2.w[i] + 2 * k3.w[i] + k4.w[i]);
  }
  const R norm = std::sqrt(x.q[0] * x.q[0] + x.q[1] * x.q[1] + x.q[2] * x.q[2] + x.q[3] * x.q[3]);
  LongDoubleTruth t;
  for (int i = 0; i < 4; ++i) t.beta[i] = x.q[i] / norm;
  for (int i = 0; i < 3; ++i) t.omega[i] = x.w[i];
  return t;
}

/// The principal angle between the attitude of an MRP set and a quaternion, from the chord
/// |beta_a -+ beta_b| (accurate for small angles, unlike acos of the dot product).
inline double angle_to(const Vec3& sigma, const LongDoubleTruth& t) {
  const long double s2 = sigma.squaredNorm();
  const long double b[4] = {(1 - s2) / (1 + s2), 2 * sigma[0] / (1 + s2), 2 * sigma[1] / (1 + s2), 2 * sigma[2] / (1 + s2)};
  long double dm = 0, dp = 0;
  for (int i = 0; i < 4; ++i) {
    dm += (b[i] - t.beta[i]) * (b[i] - t.beta[i]);
    dp += (b[i] + t.beta[i]) * (b[i] + t.beta[i]);
  }
  return static_cast<double>(4.0L * std::asin(std::sqrt(std::min(dm, dp)) / 2.0L));
}
inline double omega_error(const Vec3& omega, const LongDoubleTruth& t) {
  long double d = 0;
  for (int i = 0; i < 3; ++i) d += (omega[i] - t.omega[i]) * (omega[i] - t.omega[i]);
  return static_cast<double>(std::sqrt(d));
}

}  // namespace marsatt::test
