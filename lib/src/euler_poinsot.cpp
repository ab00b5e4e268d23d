#include "marsatt/euler_poinsot.hpp"

#include <boost/math/special_functions/ellint_rf.hpp>
#include <boost/math/special_functions/ellint_rj.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "marsatt/kinematics.hpp"

namespace marsatt {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Carlson's symmetric integrals: well conditioned for arguments formed without cancellation.
// Boost reports arguments outside their domain (two zeros, from an underflow in a state of
// 1e-160 rad/s) as std::domain_error: a run stops with one line, as for any numerical fault.
double rf(double x, double y, double z) {
  try {
    return boost::math::ellint_rf(x, y, z);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("euler-poinsot: ") + e.what());
  }
}
double rj(double x, double y, double z, double p) {
  try {
    return boost::math::ellint_rj(x, y, z, p);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("euler-poinsot: ") + e.what());
  }
}

// M(e, angle): the DCM [FB] of the frame F turned from B by angle about the unit vector e;
// 1 - cos written as 2 sin^2(angle / 2), exact for small angles.
Mat3 turn(const Vec3& e, double angle) {
  const double s = std::sin(angle), h = std::sin(0.5 * angle);
  return (1.0 - 2.0 * h * h) * Mat3::Identity() - s * tilde(e) + (2.0 * h * h) * (e * e.transpose());
}

}  // namespace

void jacobi_sn_cn_dn(double u, double m, double m1, double& sn, double& cn, double& dn) {
  if (m1 <= 0.0) {  // k = 1
    sn = std::tanh(u);
    cn = 1.0 / std::cosh(u);
    dn = cn;
    return;
  }
  if (m1 <= 1e-16 && std::abs(u) <= 0.25 * std::log(16.0 / m1) + 1.0) {
    // k' <= 1e-8 and |u| within about K/2 (the EulerPoinsot class keeps its offsets there):
    // the first order in m1 about k = 1 (A&S 16.15.1-3). Its neglected term is of order
    // (m1 e^{2u})^2 <= (16 k')^2 relative, below the rounding, where the AGM would give cn
    // and dn only to an absolute 1e-16 / cn (its asin is evaluated next to 1).
    const double th = std::tanh(u), sech = 1.0 / std::cosh(u), sc = std::sinh(u) * std::cosh(u);
    sn = th + 0.25 * m1 * (sc - u) * sech * sech;
    cn = sech - 0.25 * m1 * (sc - u) * th * sech;
    dn = sech + 0.25 * m1 * (sc + u) * th * sech;
    return;
  }
  if (m <= 0.0) {  // k = 0
    sn = std::sin(u);
    cn = std::cos(u);
    dn = 1.0;
    return;
  }
  // The AGM of (1, k') with c_n = (a_{n-1} - b_{n-1}) / 2 = c_{n-1}^2 / (4 a_n), no cancellation.
  constexpr int kMax = 40;  // k' = 1e-150 needs 14
  double a[kMax + 1], c[kMax + 1];
  a[0] = 1.0;
  c[0] = std::sqrt(m);
  double b = std::sqrt(m1);
  int n = 0;
  while (n < kMax && c[n] > 0x1p-54 * a[n]) {
    a[n + 1] = 0.5 * (a[n] + b);
    c[n + 1] = c[n] * c[n] / (4.0 * a[n + 1]);
    b = std::sqrt(a[n] * b);
    ++n;
  }
  double phi = std::ldexp(a[n] * u, n);
  for (int i = n; i > 0; --i) phi = 0.5 * (phi + std::asin(c[i] * std::sin(phi) / a[i]));
  sn = std::sin(phi);
  cn = std::cos(phi);
  dn = std::sqrt(m1 + m * cn * cn);
}

namespace {
// sn, cn, dn at u = quarter K + r for quarter in {-1, 0, 1}, r in about [-K/2, K/2]: at the
// quarter periods by sn(r + K) = cd(r), cn(r + K) = -k' sd(r), dn(r + K) = k' nd(r) (DLMF
// 22.4.3) and sn(r - K) = -cd(r), cn(r - K) = k' sd(r), so that cn and dn keep their relative
// accuracy where they are small (near the separatrix, at sn = +-1), which the AGM at u near K
// does not (its asin is evaluated next to 1 there).
void jacobi_at_quarter(int quarter, double r, double m, double m1, double& sn, double& cn, double& dn) {
  double s, c, d;
  jacobi_sn_cn_dn(r, m, m1, s, c, d);
  if (quarter == 0) {
    sn = s;
    cn = c;
    dn = d;
    return;
  }
  const double kp = std::sqrt(m1);
  sn = quarter * c / d;
  cn = -quarter * kp * s / d;
  dn = kp / d;
}
}  // namespace

EulerPoinsot::EulerPoinsot(const Mat3& inertia_B, const State& x0) {
  if (!inertia_B.allFinite() || !x0.allFinite()) throw std::invalid_argument("euler-poinsot: non-finite input");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_B);
  I_ = eig.eigenvalues();  // ascending
  V_ = eig.eigenvectors();
  if (V_.determinant() < 0.0) V_.col(2) = -V_.col(2);
  if (!(I_[0] > 0.0)) throw std::invalid_argument("euler-poinsot: inertia must be positive definite");

  const Vec3 omega0_B = x0.tail<3>();
  const Mat3 dcm_BN0 = mrp_to_dcm(x0.head<3>());
  const Vec3 w = V_.transpose() * omega0_B;
  T_ = 0.5 * w.dot(I_.cwiseProduct(w));
  H_ = I_.cwiseProduct(w).norm();

  // Two moments equal to the eigen-solver's resolution: the symmetric top (the sphere when all
  // three are). s_B is the distinct axis, omega_r = (I_t - I_s) omega_s / I_t the body-frame
  // rate of omega about it, H_B / I_t the precession about H.
  const double same = 4.0 * std::numeric_limits<double>::epsilon() * I_[2];
  const bool low_pair = I_[1] - I_[0] <= same, high_pair = I_[2] - I_[1] <= same;
  if (low_pair || high_pair) {
    const int s_axis = high_pair && !low_pair ? 0 : 2;
    const double I_s = low_pair && high_pair ? I_.mean() : I_[s_axis];
    const double I_t = low_pair && high_pair ? I_s : (high_pair ? 0.5 * (I_[1] + I_[2]) : 0.5 * (I_[0] + I_[1]));
    const Vec3 s_B = V_.col(s_axis);
    const double omega_s = s_B.dot(omega0_B);
    const Vec3 H_B = I_t * (omega0_B - omega_s * s_B) + I_s * omega_s * s_B;
    kind_ = Kind::symmetric_top;
    init_closed_form(s_B, (I_t - I_s) * omega_s / I_t, H_B / I_t, dcm_BN0);
    return;
  }

  // Delta_j = H^2 - 2 T I_j = sum_i I_i (I_i - I_j) w_i^2: the j term is zero, so for the
  // smallest and the largest moment every term has one sign (no cancellation); for the middle
  // one the sign is the polhode family and the size the distance from the separatrix.
  auto delta = [&](int j) {
    double d = 0.0;
    for (int i = 0; i < 3; ++i)
      if (i != j) d += I_[i] * (I_[i] - I_[j]) * w[i] * w[i];
    return d;
  };
  const double d_min = delta(0), d_mid = delta(1), d_max = delta(2);
  circles_max_ = d_mid >= 0.0;  // H^2 / 2T at or above the middle moment
  a_ = circles_max_ ? 2 : 0;
  b_ = 1;
  c_ = circles_max_ ? 0 : 2;
  x_ = (a_ + 1) % 3;
  y_ = (a_ + 2) % 3;
  const double Ia = I_[a_], Ib = I_[b_], Ic = I_[c_];
  const double Da = circles_max_ ? d_max : d_min, Dc = circles_max_ ? d_min : d_max;
  // Amplitudes: omega_a = A dn, omega_b = B sn, omega_c = C cn.
  A_ = std::sqrt(Dc / (Ia * (Ia - Ic)));
  B_ = std::sqrt(Da / (Ib * (Ib - Ia)));
  C_ = std::sqrt(Da / (Ic * (Ic - Ia)));
  if (!(B_ > 0.0 && C_ > 0.0) || (w[a_] == 0.0 && w[c_] == 0.0)) {
    // at rest, or a pure spin about a principal axis (the middle one too): omega constant
    kind_ = Kind::constant_rotation;
    const double rate = omega0_B.norm();
    init_closed_form(rate > 0.0 ? Vec3(omega0_B / rate) : Vec3::UnitZ(), 0.0, omega0_B, dcm_BN0);
    return;
  }
  // k^2 and k'^2, each a product of cancellation-free factors; their sum is 1 to rounding.
  m_ = (Ic - Ib) * Da / ((Ia - Ib) * Dc);
  m1_ = (Ia - Ic) * d_mid / ((Ia - Ib) * Dc);
  const double sum = m_ + m1_;
  m_ /= sum;
  m1_ /= sum;
  kind_ = m1_ > 0.0 ? Kind::elliptic : Kind::separatrix;
  sign_a_ = w[a_] >= 0.0 ? 1.0 : -1.0;
  // On the separatrix cn = sech > 0: the sign of omega_c goes into its amplitude.
  sign_c_ = kind_ == Kind::separatrix && w[c_] < 0.0 ? -1.0 : 1.0;
  K_ = kind_ == Kind::separatrix ? kInf : rf(0.0, m1_, 1.0);

  // Phase: sn(u0) = omega_b / B, cn(u0) = omega_c / C, held as u0 = q0 K + r0 with the offset
  // r0 from the nearer quarter period. In the first quadrant u = F(phi) = K - F(psi) with
  // tan psi = 1 / (k' tan phi) (Carlson's R_F, 1 - k^2 sin^2 = cos^2 + k'^2 sin^2, no
  // cancellation); the other quadrants by F(pi - phi) = 2K - F(phi) and F(-phi) = -F(phi).
  double s0 = w[b_] / B_, c0 = sign_c_ * w[c_] / C_;
  const double r = std::hypot(s0, c0);
  s0 /= r;
  c0 /= r;
  const double as = std::abs(s0), ac = std::abs(c0);
  if (kind_ == Kind::separatrix && !(ac > 0.0)) {  // omega_c / C below the smallest double: on the axis
    kind_ = Kind::constant_rotation;
    const double rate = omega0_B.norm();
    init_closed_form(Vec3(omega0_B / rate), 0.0, omega0_B, dcm_BN0);
    return;
  }
  // F(phi): on the separatrix atanh(sin phi) = ln((1 + |s|) / c), exact however close to the
  // unstable axis (c down to the smallest double; R_F's arguments would underflow); elsewhere
  // R_F, or infinity when both its first arguments underflow (then the quarter K is nearer).
  const double y = ac * ac + m1_ * as * as;
  const double F_phi = kind_ == Kind::separatrix ? std::log((1.0 + as) / ac)
                       : y > 0.0                 ? as * rf(ac * ac, y, 1.0)
                                                 : kInf;
  int q1 = 0;  // first quadrant: u1 = q1 K + r1
  double r1 = F_phi;
  if (kind_ == Kind::elliptic) {
    const double kp = std::sqrt(m1_), rho = std::hypot(ac, kp * as);
    const double sp = ac / rho, cp = kp * as / rho;  // sin psi, cos psi
    const double F_psi = sp * rf(cp * cp, cp * cp + m1_ * sp * sp, 1.0);
    if (F_psi < F_phi) {
      q1 = 1;
      r1 = -F_psi;
    }
  }
  if (c0 >= 0.0) {  // u = +-u1
    q0_ = s0 >= 0.0 ? q1 : -q1;
    r0_ = s0 >= 0.0 ? r1 : -r1;
  } else {  // u = +-(2K - u1)
    q0_ = s0 >= 0.0 ? 2 - q1 : q1 - 2;
    r0_ = s0 >= 0.0 ? -r1 : r1;
  }
  // lambda = du/dt from Euler's equation for omega_b: I_b omega_b' = sigma (I_c - I_a) omega_c omega_a,
  // sigma = +1 when (b, c, a) is cyclic; C / B = sqrt(I_b (I_b - I_a) / (I_c (I_c - I_a))).
  const double sigma = c_ == (b_ + 1) % 3 ? 1.0 : -1.0;
  lambda_ = sigma * sign_a_ * sign_c_ * (Ic - Ia) * std::sqrt(Ib * (Ib - Ia) / (Ic * (Ic - Ia))) * A_ / Ib;

  // Precession: psi_dot = H (2T - Ia wa^2) / (H^2 - Ia^2 wa^2) = H / Ia + H (2T Ia - H^2) /
  // (Ia D0 (1 - n sn^2)) with D0 = H^2 - Ia^2 A^2 = Ic Delta_a / (Ic - Ia), so that
  // psi_coeff = -H (Ic - Ia) / (Ia Ic lambda) and n = Ia (Ic - Ib) / (Ic (Ia - Ib)) < 0, both
  // free of the invariants.
  psi_rate_ = H_ / Ia;
  psi_coeff_ = -H_ * (Ic - Ia) / (Ia * Ic * lambda_);
  n_ = Ia * (Ic - Ib) / (Ic * (Ia - Ib));
  Pi_complete_ = kind_ == Kind::separatrix ? kInf : rf(0.0, m1_, 1.0) + n_ / 3.0 * rj(0.0, m1_, 1.0, 1.0 - n_);
  Pi_at_u0_ = Pi_at(0.0);
  w0_P_ = w;
  double cn0;
  jacobi_at(0.0, sn0_, cn0, dn0_);

  // The angular-momentum frame from the initial attitude: [B'H](0) with psi = 0.
  Mat3 perm = Mat3::Zero();  // [B'P]: rows pick x, y, a
  perm(0, x_) = perm(1, y_) = perm(2, a_) = 1.0;
  dcm_BBp_ = V_ * perm.transpose();
  const Mat3 bh0 = nutation_spin(I_.cwiseProduct(w) / H_);
  dcm_HN_ = bh0.transpose() * dcm_BBp_.transpose() * dcm_BN0;
}

void EulerPoinsot::init_closed_form(const Vec3& s_B, double omega_r, const Vec3& w_p_B0, const Mat3& dcm_BN0) {
  s_B_ = s_B;
  omega_r_ = omega_r;
  w_p_B0_ = w_p_B0;
  dcm_BN0_ = dcm_BN0;
  omega_p_ = w_p_B0.norm();
  h_N_ = omega_p_ > 0.0 ? Vec3(dcm_BN0.transpose() * w_p_B0 / omega_p_) : Vec3::UnitZ();
}

// theta = atan2(|h_xy|, h_a), not acos(h_a), which loses half the digits near a pure spin.
Mat3 EulerPoinsot::nutation_spin(const Vec3& h) const {
  return rot3(std::atan2(h[x_], h[y_])) * rot1(std::atan2(std::hypot(h[x_], h[y_]), h[a_]));
}

double EulerPoinsot::omega_period_s() const {
  switch (kind_) {
    case Kind::elliptic: return 4.0 * K_ / std::abs(lambda_);
    case Kind::symmetric_top: return omega_r_ != 0.0 ? 2.0 * kPi / std::abs(omega_r_) : kInf;
    default: return kInf;
  }
}

// sn, cn, dn at u0 + lambda t = (q0 + shift) K + r, r within K/2 of zero; the quarter taken
// mod 4 with sn(u + 2K) = -sn(u), cn(u + 2K) = -cn(u), dn(u + 2K) = dn(u).
void EulerPoinsot::jacobi_at(double t, double& sn, double& cn, double& dn, long long* quarter, double* offset) const {
  double r = r0_ + lambda_ * t;
  long long q = q0_;
  if (kind_ == Kind::elliptic) {
    const double shift = std::round(r / K_);
    if (!(std::abs(shift) < 1e18))  // NaN or beyond a long long: a state far outside any mission
      throw std::runtime_error("euler-poinsot: the elliptic argument is not finite or out of range");
    q += static_cast<long long>(shift);
    r -= shift * K_;
  }
  if (quarter) *quarter = q;
  if (offset) *offset = r;
  const long long q4 = ((q % 4) + 4) % 4;  // 0, 1, 2, 3
  jacobi_at_quarter(q4 == 1 ? 1 : (q4 == 3 ? -1 : 0), r, m_, m1_, sn, cn, dn);
  if (q4 == 2) {  // 0 + 2K (quarter 3 is -K, taken above)
    sn = -sn;
    cn = -cn;
  }
}

Vec3 EulerPoinsot::omega_P(double t) const {
  double sn, cn, dn;
  jacobi_at(t, sn, cn, dn);
  Vec3 w;
  // Near a pure spin (m small, dn within m of 1) omega_a = A dn is its start value plus the
  // change A (dn - dn0) = A m (sn0^2 - sn^2) / (dn + dn0), so that it keeps its last bit and no
  // rounding of dn near 1 drifts it step after step. Elsewhere (dn as small as k', near the
  // separatrix) A dn directly: there sn0^2 - sn^2 is a difference of numbers near 1.
  w[a_] = m_ <= 0.5 ? w0_P_[a_] + sign_a_ * A_ * m_ * ((sn0_ - sn) * (sn0_ + sn)) / (dn + dn0_) : sign_a_ * A_ * dn;
  w[b_] = B_ * sn;
  w[c_] = sign_c_ * C_ * cn;
  return w;
}

// Pi(n; am(u), k), continuous in u: Pi(n; am(w + 2jK)) = 2j Pi(n, k) + Pi(n; am(w)) with
// w in [-K, K], and for |am| <= pi/2, Pi = sn R_F(cn^2, dn^2, 1) + (n / 3) sn^3 R_J(cn^2, dn^2,
// 1, 1 - n sn^2), sn, cn, dn taken at the quarter so that cn^2 and dn^2 are accurate.
double EulerPoinsot::Pi_at(double t) const {
  double sn, cn, dn, r;
  long long q;
  jacobi_at(t, sn, cn, dn, &q, &r);
  // w = u - 2jK: an even quarter q = 2j gives w = r; an odd one w = -K + r (r >= 0) or K + r.
  const long long j = q % 2 == 0 ? q / 2 : (r >= 0.0 ? (q + 1) / 2 : (q - 1) / 2);
  if (j % 2 != 0) sn = -sn;  // sn(w) = (-1)^j sn(u); cn^2, dn^2 unchanged
  if (kind_ == Kind::separatrix) {
    // k = 1: Pi(n; am u, 1) = int ds / ((1 - n s^2)(1 - s^2)) = [atanh(s) + sqrt(-n) atan(sqrt(-n) s)]
    // / (1 - n) with s = tanh u, so atanh(s) = u: no special function, no underflow.
    const double u = r, v = std::sqrt(-n_);
    return (u + v * std::atan(v * std::tanh(u))) / (1.0 - n_);
  }
  const double c2 = cn * cn, d2 = dn * dn;
  const double base = sn * rf(c2, d2, 1.0) + n_ / 3.0 * sn * sn * sn * rj(c2, d2, 1.0, 1.0 - n_ * sn * sn);
  return j == 0 ? base : 2.0 * static_cast<double>(j) * Pi_complete_ + base;
}

Vec3 EulerPoinsot::omega_B(double t) const {
  if (kind_ == Kind::constant_rotation || kind_ == Kind::symmetric_top)
    return omega_r_ * s_B_ + turn(s_B_, omega_r_ * t) * w_p_B0_;
  return V_ * omega_P(t);
}

Mat3 EulerPoinsot::dcm_BN(double t) const {
  if (kind_ == Kind::constant_rotation || kind_ == Kind::symmetric_top)
    return turn(s_B_, omega_r_ * t) * dcm_BN0_ * turn(h_N_, omega_p_ * t);
  return dcm_BN(t, omega_P(t));
}

Mat3 EulerPoinsot::dcm_BN(double t, const Vec3& omega_P_t) const {
  const Vec3 h = I_.cwiseProduct(omega_P_t) / H_;
  const double psi = psi_rate_ * t + psi_coeff_ * (Pi_at(t) - Pi_at_u0_);
  return dcm_BBp_ * nutation_spin(h) * rot3(psi) * dcm_HN_;
}

State EulerPoinsot::state(double t) const {
  if (kind_ == Kind::constant_rotation || kind_ == Kind::symmetric_top)
    return make_state(dcm_to_mrp(dcm_BN(t)), omega_B(t));
  const Vec3 w_P = omega_P(t);  // once, for both the attitude and the rate
  return make_state(dcm_to_mrp(dcm_BN(t, w_P)), V_ * w_P);
}

}  // namespace marsatt
