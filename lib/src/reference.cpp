#include "marsatt/reference.hpp"

#include <limits>
#include <stdexcept>

#include "marsatt/kinematics.hpp"

namespace marsatt {

std::string_view rate_method_name(RateMethod m) {
  switch (m) {
    case RateMethod::closed_form: return "closed_form";
    case RateMethod::forward: return "forward";
    case RateMethod::central: return "central";
    case RateMethod::backward: return "backward";
  }
  return "?";
}

std::optional<RateMethod> rate_method_from_name(std::string_view name) {
  for (RateMethod m : {RateMethod::closed_form, RateMethod::forward, RateMethod::central, RateMethod::backward})
    if (name == rate_method_name(m)) return m;
  return std::nullopt;
}

std::string_view tilde_reading_name(TildeReading r) {
  switch (r) {
    case TildeReading::antisymmetric: return "antisymmetric";
    case TildeReading::vee: return "vee";
    case TildeReading::upper: return "upper";
    case TildeReading::lower: return "lower";
    case TildeReading::inertial: return "inertial";
  }
  return "?";
}

std::optional<TildeReading> tilde_reading_from_name(std::string_view name) {
  for (TildeReading r :
       {TildeReading::antisymmetric, TildeReading::vee, TildeReading::upper, TildeReading::lower, TildeReading::inertial})
    if (name == tilde_reading_name(r)) return r;
  return std::nullopt;
}

Vec3 read_tilde(const Mat3& W, TildeReading reading) {
  // [a~] = [[0, -a3, a2], [a3, 0, -a1], [-a2, a1, 0]]
  switch (reading) {
    case TildeReading::antisymmetric: return untilde(W);
    case TildeReading::vee:
    case TildeReading::inertial: return Vec3(W(2, 1), W(0, 2), W(1, 0));
    case TildeReading::upper: return Vec3(-W(1, 2), W(0, 2), -W(0, 1));
    case TildeReading::lower: return Vec3(W(2, 1), -W(2, 0), W(1, 0));
  }
  return untilde(W);
}

Reference sun_reference() {
  Reference r;
  r.dcm_RN << -1.0, 0.0, 0.0,  //
      0.0, 0.0, 1.0,           //
      0.0, 1.0, 0.0;
  r.omega_RN_N.setZero();
  return r;
}

Reference nadir_reference(const OrbitState& lmo, double lmo_rate_rad_s) {
  Reference r;
  r.dcm_RN = Vec3(-1.0, 1.0, -1.0).asDiagonal() * lmo.dcm_HN;
  r.omega_RN_N = lmo_rate_rad_s * lmo.dcm_HN.row(2).transpose();  // theta_dot i_h
  return r;
}

Mat3 gmo_dcm_RN(const Vec3& r_LMO_N, const Vec3& r_GMO_N, bool dr_reversed) {
  const Vec3 dr = dr_reversed ? Vec3(r_LMO_N - r_GMO_N) : Vec3(r_GMO_N - r_LMO_N);
  const Vec3 n3 = Vec3::UnitZ();
  // Undefined when the spacecraft coincide or dr is along n3: NaN, which the driver reports
  // (Eigen's normalized() would silently return a zero vector).
  if (dr.norm() == 0.0 || dr.cross(n3).norm() == 0.0) return Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
  const Vec3 r1 = -dr.normalized();
  const Vec3 r2 = dr.cross(n3).normalized();
  const Vec3 r3 = r1.cross(r2);
  Mat3 c;
  c.row(0) = r1.transpose();
  c.row(1) = r2.transpose();
  c.row(2) = r3.transpose();
  return c;
}

Reference gmo_reference(const OrbitState& lmo, const OrbitState& gmo, bool dr_reversed) {
  const double s = dr_reversed ? -1.0 : 1.0;
  const Vec3 dr = s * (gmo.r_N - lmo.r_N);
  const Vec3 dv = s * (gmo.v_N - lmo.v_N);
  const Vec3 n3 = Vec3::UnitZ();
  Reference r;
  r.dcm_RN = gmo_dcm_RN(lmo.r_N, gmo.r_N, dr_reversed);
  const Vec3 r1 = r.dcm_RN.row(0).transpose();
  const Vec3 r3 = r.dcm_RN.row(2).transpose();
  // r1 turns with dr (the first term); r2, r3 also roll about r1 as dr x n3 turns (the second).
  r.omega_RN_N = dr.cross(dv) / dr.squaredNorm() + (dv.cross(n3).dot(r3) / dr.cross(n3).norm()) * r1;
  return r;
}

Reference gmo_reference(const CircularOrbit& lmo, const CircularOrbit& gmo, double t,
                        RateMethod method, double h, bool dr_reversed, TildeReading reading) {
  if (method == RateMethod::closed_form) return gmo_reference(orbit_state(lmo, t), orbit_state(gmo, t), dr_reversed);
  if (!(h > 0.0)) throw std::invalid_argument("finite-difference step h must be > 0");
  auto dcm = [&](double tt) { return gmo_dcm_RN(lmo.position_N(tt), gmo.position_N(tt), dr_reversed); };
  Reference r;
  r.dcm_RN = dcm(t);
  const Mat3 dcm_dot = method == RateMethod::forward    ? Mat3((dcm(t + h) - r.dcm_RN) / h)
                       : method == RateMethod::backward ? Mat3((r.dcm_RN - dcm(t - h)) / h)
                                                        : Mat3((dcm(t + h) - dcm(t - h)) / (2.0 * h));
  // Eq. 18: d[RN]/dt = -[omega~][RN], omega in R components; eq. 19 solves for it. The
  // antisymmetric part is taken by default, which removes the symmetric part of the truncation
  // error; the other readings are slips seen in course code. The inertial one takes the
  // difference in N, [omega~]_N = [RN]^T [omega~] [RN] = -[RN]^T d[RN]/dt, and reads its elements as
  // N components: the same rate for an exact derivative, not for a difference's symmetric error.
  if (reading == TildeReading::inertial) {
    r.omega_RN_N = read_tilde(-r.dcm_RN.transpose() * dcm_dot, reading);
    return r;
  }
  const Vec3 omega_RN_R = read_tilde(-dcm_dot * r.dcm_RN.transpose(), reading);
  r.omega_RN_N = r.dcm_RN.transpose() * omega_RN_R;
  return r;
}

}  // namespace marsatt
