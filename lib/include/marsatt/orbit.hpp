#pragma once
// Circular orbits described by 3-1-3 Euler angles (Omega, i, theta(t)), theta = theta0 + rate t.
#include "marsatt/types.hpp"

namespace marsatt {

class CircularOrbit {
 public:
  CircularOrbit() = default;
  /// r [km], theta_dot [rad/s] (the stated rate, not sqrt(mu/r^3)), Omega, i, theta0 [rad].
  CircularOrbit(double radius_km, double rate_rad_s, double raan_rad, double inclination_rad, double theta0_rad);

  double radius_km() const { return radius_km_; }
  double rate_rad_s() const { return rate_rad_s_; }
  double raan_rad() const { return raan_rad_; }
  double inclination_rad() const { return inclination_rad_; }
  double theta0_rad() const { return theta0_rad_; }

  double theta(double t_s) const { return theta0_rad_ + rate_rad_s_ * t_s; }
  /// [HN] = M3(theta) M1(i) M3(Omega): rows i_r, i_theta, i_h in N components.
  Mat3 dcm_HN(double t_s) const;
  /// Inertial position r_N [km].
  Vec3 position_N(double t_s) const;
  /// Inertial velocity v_N [km/s] (r theta_dot along i_theta).
  Vec3 velocity_N(double t_s) const;

 private:
  double radius_km_ = 0.0;
  double rate_rad_s_ = 0.0;
  double raan_rad_ = 0.0;
  double inclination_rad_ = 0.0;
  double theta0_rad_ = 0.0;
  Mat3 dcm_node_ = Mat3::Identity();  // M1(i) M3(Omega), constant: only theta moves
};

/// Position, velocity and Hill frame of one orbit at one instant.
struct OrbitState {
  Mat3 dcm_HN;
  Vec3 r_N;  ///< km
  Vec3 v_N;  ///< km/s
};
OrbitState orbit_state(const CircularOrbit& orbit, double t_s);

/// The LMO spacecraft's orbit of the capstone (400 km circular).
CircularOrbit capstone_lmo();
/// The GMO mother spacecraft's orbit of the capstone.
CircularOrbit capstone_gmo();

}  // namespace marsatt
