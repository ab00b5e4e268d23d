#include "marsatt/orbit.hpp"

#include <cmath>

#include "marsatt/kinematics.hpp"

namespace marsatt {

CircularOrbit::CircularOrbit(double radius_km, double rate_rad_s, double raan_rad, double inclination_rad,
                             double theta0_rad)
    : radius_km_(radius_km),
      rate_rad_s_(rate_rad_s),
      raan_rad_(raan_rad),
      inclination_rad_(inclination_rad),
      theta0_rad_(theta0_rad),
      dcm_node_(rot1(inclination_rad) * rot3(raan_rad)) {}

Mat3 CircularOrbit::dcm_HN(double t_s) const {
  // M3(theta) [node] without the matrix product: only the first two rows turn with theta.
  const double c = std::cos(theta(t_s)), s = std::sin(theta(t_s));
  Mat3 m;
  m.row(0) = c * dcm_node_.row(0) + s * dcm_node_.row(1);
  m.row(1) = -s * dcm_node_.row(0) + c * dcm_node_.row(1);
  m.row(2) = dcm_node_.row(2);
  return m;
}

OrbitState orbit_state(const CircularOrbit& orbit, double t_s) {
  OrbitState s;
  s.dcm_HN = orbit.dcm_HN(t_s);
  s.r_N = orbit.radius_km() * s.dcm_HN.row(0).transpose();
  s.v_N = orbit.radius_km() * orbit.rate_rad_s() * s.dcm_HN.row(1).transpose();
  return s;
}

Vec3 CircularOrbit::position_N(double t_s) const { return orbit_state(*this, t_s).r_N; }
Vec3 CircularOrbit::velocity_N(double t_s) const { return orbit_state(*this, t_s).v_N; }

CircularOrbit capstone_lmo() {
  return {3796.19, 0.000884797, deg_to_rad(20.0), deg_to_rad(30.0), deg_to_rad(60.0)};
}

CircularOrbit capstone_gmo() {
  return {20424.2, 0.0000709003, deg_to_rad(0.0), deg_to_rad(0.0), deg_to_rad(250.0)};
}

}  // namespace marsatt
