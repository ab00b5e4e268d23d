#include "marsatt/euler_poinsot.hpp"

#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <cmath>
#include <stdexcept>

#include "marsatt/kinematics.hpp"

namespace marsatt {

namespace {
// The spin-axis test: relative distance of H^2 / 2T from the middle moment below which the
// motion is on (or numerically indistinguishable from) the separatrix, where k -> 1 and the
// period diverges.
constexpr double kSeparatrixTol = 1e-10;
}  // namespace

EulerPoinsot::EulerPoinsot(const Mat3& inertia_B, const State& x0) {
  if (!inertia_B.allFinite() || !x0.allFinite()) throw std::invalid_argument("euler-poinsot: non-finite input");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_B);
  I_ = eig.eigenvalues();  // ascending
  V_ = eig.eigenvectors();
  if (V_.determinant() < 0.0) V_.col(2) = -V_.col(2);
  if (!(I_[0] > 0.0)) throw std::invalid_argument("euler-poinsot: inertia must be positive definite");
  if (I_[1] - I_[0] < 1e-12 * I_[2] || I_[2] - I_[1] < 1e-12 * I_[2])
    throw std::invalid_argument("euler-poinsot: the principal moments must be distinct (axisymmetric body)");

  const Vec3 w = V_.transpose() * x0.tail<3>();
  T_ = 0.5 * w.dot(I_.cwiseProduct(w));
  H_ = I_.cwiseProduct(w).norm();
  if (!(T_ > 0.0)) throw std::invalid_argument("euler-poinsot: the body must rotate (T > 0)");
  const double d = H_ * H_ / (2.0 * T_);  // between I_min and I_max
  if (std::abs(d - I_[1]) <= kSeparatrixTol * I_[1])
    throw std::invalid_argument("euler-poinsot: the motion is on the separatrix (H^2/2T = middle moment), k = 1");
  circles_max_ = d > I_[1];
  a_ = circles_max_ ? 2 : 0;
  b_ = 1;
  c_ = circles_max_ ? 0 : 2;
  x_ = (a_ + 1) % 3;
  y_ = (a_ + 2) % 3;
  const double Ia = I_[a_], Ib = I_[b_], Ic = I_[c_];
  const double H2 = H_ * H_, T2 = 2.0 * T_;
  // Amplitudes from T and H where sn = 0 (omega_b = 0) and cn = 0 (omega_c = 0).
  A_ = std::sqrt((H2 - T2 * Ic) / (Ia * (Ia - Ic)));
  C_ = std::sqrt(std::max(0.0, (H2 - T2 * Ia) / (Ic * (Ic - Ia))));
  B_ = std::sqrt(std::max(0.0, (H2 - T2 * Ia) / (Ib * (Ib - Ia))));
  const double a_at_cn0 = (H2 - T2 * Ib) / (Ia * (Ia - Ib));  // omega_a^2 where cn = 0
  k_ = std::sqrt(std::clamp(1.0 - a_at_cn0 / (A_ * A_), 0.0, 1.0));
  if (!(B_ > 0.0 && C_ > 0.0))
    throw std::invalid_argument("euler-poinsot: pure spin about a principal axis (use the constant rotation)");
  K_ = std::comp_ellint_1(k_);

  // Phase: sn(u0) = omega_b / B, cn(u0) = omega_c / C; the amplitude gives u0 = F(am, k).
  const double phi0 = std::atan2(w[b_] / B_, w[c_] / C_);
  u0_ = std::ellint_1(k_, phi0);  // phi0 in [-pi, pi]: fold |phi0| > pi/2 by symmetry
  if (phi0 > kPi / 2) u0_ = 2.0 * K_ - std::ellint_1(k_, kPi - phi0);
  if (phi0 < -kPi / 2) u0_ = -2.0 * K_ - std::ellint_1(k_, -kPi - phi0);
  sign_a_ = w[a_] >= 0.0 ? 1.0 : -1.0;
  // lambda's size from Euler's equation for omega_b; its sign from the actual omega_dot.
  lambda_ = std::abs((Ic - Ia) * C_ * A_ / (Ib * B_));
  const Vec3 wdot = (-w.cross(I_.cwiseProduct(w))).cwiseQuotient(I_);
  double sn0, cn0, dn0;
  sn0 = boost::math::jacobi_elliptic(k_, u0_, &cn0, &dn0);
  const double db = B_ * cn0 * dn0, dc = -C_ * sn0 * dn0;  // d/du of omega_b, omega_c
  const double s = std::abs(db) > std::abs(dc) ? wdot[b_] / db : wdot[c_] / dc;
  if (s < 0.0) lambda_ = -lambda_;

  // Precession: psi_dot = H (2T - Ia wa^2) / (H^2 - Ia^2 wa^2), wa^2 = A^2 (1 - k^2 sn^2):
  // psi_dot = H/Ia + H (2T Ia - H^2) / (Ia D0) / (1 - n sn^2), D0 = H^2 - Ia^2 A^2, n = -Ia^2 A^2 k^2 / D0.
  const double D0 = H2 - Ia * Ia * A_ * A_;
  psi_rate_ = H_ / Ia;
  n_ = -Ia * Ia * A_ * A_ * k_ * k_ / D0;
  psi_coeff_ = H_ * (T2 * Ia - H2) / (Ia * D0 * lambda_);
  Pi_complete_ = std::comp_ellint_3(k_, n_);
  Pi_at_u0_ = Pi_of_amplitude(amplitude(u0_));

  // The angular-momentum frame from the initial attitude: [B'H](0) with psi = 0.
  Mat3 perm = Mat3::Zero();  // [B'P]: rows pick x, y, a
  perm(0, x_) = perm(1, y_) = perm(2, a_) = 1.0;
  dcm_BBp_ = V_ * perm.transpose();
  const Mat3 bh0 = nutation_spin(I_.cwiseProduct(w) / H_);
  dcm_HN_ = bh0.transpose() * dcm_BBp_.transpose() * mrp_to_dcm(x0.head<3>());
}

Mat3 EulerPoinsot::nutation_spin(const Vec3& h) const {
  return rot3(std::atan2(h[x_], h[y_])) * rot1(std::acos(std::clamp(h[a_], -1.0, 1.0)));
}

double EulerPoinsot::omega_period_s() const { return 4.0 * K_ / std::abs(lambda_); }

Vec3 EulerPoinsot::omega_P(double u) const {
  double cn, dn;
  const double sn = boost::math::jacobi_elliptic(k_, u, &cn, &dn);
  Vec3 w;
  w[a_] = sign_a_ * A_ * dn;
  w[b_] = B_ * sn;
  w[c_] = C_ * cn;
  return w;
}

// The amplitude am(u), continuous in u: am(u + 2K) = am(u) + pi.
double EulerPoinsot::amplitude(double u) const {
  const double m = std::floor((u + K_) / (2.0 * K_));
  double cn, dn;
  const double sn = boost::math::jacobi_elliptic(k_, u - 2.0 * K_ * m, &cn, &dn);
  return m * kPi + std::atan2(sn, cn);
}

// Pi(n; phi, k) for any phi: Pi(n; m pi + r) = 2 m Pi(n, k) + Pi(n; r), r in [-pi/2, pi/2].
// std::ellint_3(k, nu, phi) integrates 1 / ((1 - nu sin^2) sqrt(1 - k^2 sin^2)) (C++17).
double EulerPoinsot::Pi_of_amplitude(double phi) const {
  const double m = std::round(phi / kPi);
  const double r = phi - m * kPi;
  return 2.0 * m * Pi_complete_ + std::copysign(std::ellint_3(k_, n_, std::abs(r)), r);
}

Vec3 EulerPoinsot::omega_B(double t) const { return V_ * omega_P(u0_ + lambda_ * t); }

Mat3 EulerPoinsot::dcm_BN(double t) const { return dcm_BN(t, omega_P(u0_ + lambda_ * t)); }

Mat3 EulerPoinsot::dcm_BN(double t, const Vec3& omega_P_t) const {
  const Vec3 h = I_.cwiseProduct(omega_P_t) / H_;
  const double psi = psi_rate_ * t + psi_coeff_ * (Pi_of_amplitude(amplitude(u0_ + lambda_ * t)) - Pi_at_u0_);
  return dcm_BBp_ * nutation_spin(h) * rot3(psi) * dcm_HN_;
}

State EulerPoinsot::state(double t) const {
  const Vec3 w_P = omega_P(u0_ + lambda_ * t);  // once, for both the attitude and the rate
  return make_state(dcm_to_mrp(dcm_BN(t, w_P)), V_ * w_P);
}

}  // namespace marsatt
