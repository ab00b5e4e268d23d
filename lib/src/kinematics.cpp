#include "marsatt/kinematics.hpp"

#include <cmath>

namespace marsatt {

Mat3 tilde(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(),  //
      a.z(), 0.0, -a.x(),   //
      -a.y(), a.x(), 0.0;
  return m;
}

Vec3 untilde(const Mat3& m) {
  return 0.5 * Vec3(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Mat3 rot1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << 1.0, 0.0, 0.0,  //
      0.0, c, s,       //
      0.0, -s, c;
  return m;
}

Mat3 rot3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 m;
  m << c, s, 0.0,  //
      -s, c, 0.0,  //
      0.0, 0.0, 1.0;
  return m;
}

Mat3 euler313_to_dcm(double t1, double t2, double t3) { return rot3(t3) * rot1(t2) * rot3(t1); }

Mat3 mrp_to_dcm(const Vec3& s) {
  // Eq. 21, entry by entry.
  const double s1 = s[0], s2 = s[1], s3 = s[2];
  const double q = s.squaredNorm();
  const double d = 1.0 - q;
  const double d2 = d * d;
  const double k = 1.0 / ((1.0 + q) * (1.0 + q));
  Mat3 c;
  c << 4.0 * (s1 * s1 - s2 * s2 - s3 * s3) + d2, 8.0 * s1 * s2 + 4.0 * s3 * d, 8.0 * s1 * s3 - 4.0 * s2 * d,  //
      8.0 * s2 * s1 - 4.0 * s3 * d, 4.0 * (-s1 * s1 + s2 * s2 - s3 * s3) + d2, 8.0 * s2 * s3 + 4.0 * s1 * d,  //
      8.0 * s3 * s1 + 4.0 * s2 * d, 8.0 * s3 * s2 - 4.0 * s1 * d, 4.0 * (-s1 * s1 - s2 * s2 + s3 * s3) + d2;
  return k * c;
}

Vec4 dcm_to_quat(const Mat3& c) {
  const double tr = c.trace();
  // Eq. 23: the squares of the four Euler parameters; pick the largest for conditioning.
  const Vec4 b2(0.25 * (1.0 + tr), 0.25 * (1.0 + 2.0 * c(0, 0) - tr),
                0.25 * (1.0 + 2.0 * c(1, 1) - tr), 0.25 * (1.0 + 2.0 * c(2, 2) - tr));
  Eigen::Index i = 0;
  b2.maxCoeff(&i);
  Vec4 b;
  // Eq. 24, solved for the other three parameters given the largest one.
  const double p01 = 0.25 * (c(1, 2) - c(2, 1));
  const double p02 = 0.25 * (c(2, 0) - c(0, 2));
  const double p03 = 0.25 * (c(0, 1) - c(1, 0));
  const double p12 = 0.25 * (c(0, 1) + c(1, 0));
  const double p31 = 0.25 * (c(2, 0) + c(0, 2));
  const double p23 = 0.25 * (c(1, 2) + c(2, 1));
  switch (i) {
    case 0: {
      const double b0 = std::sqrt(b2[0]);
      b << b0, p01 / b0, p02 / b0, p03 / b0;
      break;
    }
    case 1: {
      const double b1 = std::sqrt(b2[1]);
      b << p01 / b1, b1, p12 / b1, p31 / b1;
      break;
    }
    case 2: {
      const double b2v = std::sqrt(b2[2]);
      b << p02 / b2v, p12 / b2v, b2v, p23 / b2v;
      break;
    }
    default: {
      const double b3 = std::sqrt(b2[3]);
      b << p03 / b3, p31 / b3, p23 / b3, b3;
      break;
    }
  }
  if (b[0] < 0.0) b = -b;  // the short way round: beta0 >= 0
  return b;
}

Vec3 quat_to_mrp(const Vec4& beta) {
  const Vec4 b = beta[0] < 0.0 ? Vec4(-beta) : beta;
  return b.tail<3>() / (1.0 + b[0]);
}

Vec3 dcm_to_mrp(const Mat3& dcm) { return quat_to_mrp(dcm_to_quat(dcm)); }

Vec3 mrp_shadow(const Vec3& s) { return -s / s.squaredNorm(); }

Vec3 mrp_short(const Vec3& s) { return s.squaredNorm() > 1.0 ? mrp_shadow(s) : s; }

Vec3 mrp_start_set(const Vec3& s, const Vec3& omega) {
  const double q = s.squaredNorm();
  // + 0.0: no negative zeros from the sign change (they would print as -0)
  if (q > 1.0) return mrp_shadow(s) + Vec3::Zero();
  if (q == 1.0 && s.dot(omega) > 0.0) return -s + Vec3::Zero();  // the shadow of a unit sigma is -sigma
  return s;
}

double mrp_principal_angle(const Vec3& s) { return 4.0 * std::atan(mrp_short(s).norm()); }

Mat3 mrp_B(const Vec3& s) {
  return (1.0 - s.squaredNorm()) * Mat3::Identity() + 2.0 * tilde(s) + 2.0 * s * s.transpose();
}

Vec3 mrp_rate(const Vec3& s, const Vec3& w) {
  // 1/4 B(s) w without forming the matrix.
  return 0.25 * ((1.0 - s.squaredNorm()) * w + 2.0 * s.cross(w) + 2.0 * s.dot(w) * s);
}

namespace {
// Below this |denominator| the composition formula is 0/0-prone: use a shadow set instead.
constexpr double kMrpDenominatorFloor = 1e-5;
}  // namespace

Vec3 add_mrp(const Vec3& sigma_BN, const Vec3& sigma_FB) {
  Vec3 s1 = sigma_BN;
  const Vec3& s2 = sigma_FB;
  double den = 1.0 + s1.squaredNorm() * s2.squaredNorm() - 2.0 * s1.dot(s2);
  if (std::abs(den) < kMrpDenominatorFloor) {
    s1 = mrp_shadow(s1);
    den = 1.0 + s1.squaredNorm() * s2.squaredNorm() - 2.0 * s1.dot(s2);
  }
  const Vec3 num = (1.0 - s1.squaredNorm()) * s2 + (1.0 - s2.squaredNorm()) * s1 - 2.0 * s2.cross(s1);
  return mrp_short(num / den);
}

Vec3 sub_mrp_unguarded(const Vec3& sigma_BN, const Vec3& sigma_RN) {
  const Vec3& s1 = sigma_BN;
  const Vec3& s2 = sigma_RN;
  const double den = 1.0 + s1.squaredNorm() * s2.squaredNorm() + 2.0 * s1.dot(s2);
  return ((1.0 - s2.squaredNorm()) * s1 - (1.0 - s1.squaredNorm()) * s2 + 2.0 * s1.cross(s2)) / den;
}

Vec3 sub_mrp(const Vec3& sigma_BN, const Vec3& sigma_RN) {
  Vec3 s1 = sigma_BN;
  const Vec3& s2 = sigma_RN;
  double den = 1.0 + s1.squaredNorm() * s2.squaredNorm() + 2.0 * s1.dot(s2);
  if (std::abs(den) < kMrpDenominatorFloor) {
    s1 = mrp_shadow(s1);
    den = 1.0 + s1.squaredNorm() * s2.squaredNorm() + 2.0 * s1.dot(s2);
  }
  const Vec3 num = (1.0 - s2.squaredNorm()) * s1 - (1.0 - s1.squaredNorm()) * s2 + 2.0 * s1.cross(s2);
  return mrp_short(num / den);
}

}  // namespace marsatt
