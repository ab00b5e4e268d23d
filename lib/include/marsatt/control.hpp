#pragma once
// PD attitude control and its gain design from the capstone's requirements.
#include "marsatt/tracking.hpp"

namespace marsatt {

struct PdGains {
  double K = 0.0;  ///< attitude gain [N m]
  double P = 0.0;  ///< rate gain [N m s]
};

struct GainRequirements {
  double max_decay_time_s = 120.0;  ///< every T_i = 2 I_i / P must be <= this
  double max_damping = 1.0;         ///< every zeta_i = P / sqrt(K I_i) <= this, one equal to it
  void validate() const;
};

/// Per-axis closed-loop figures of the linearised loop, for the principal inertias I_i.
struct GainReport {
  PdGains gains;
  Vec3 principal_inertia;  ///< kg m^2 (eigenvalues of [I], ascending)
  Vec3 decay_time_s;       ///< T_i = 2 I_i / P
  Vec3 damping;            ///< zeta_i = P / sqrt(K I_i)
};

/// The gains that meet the requirements with the least effort: the smallest P with
/// max T_i = max_decay_time, then the K that puts the largest zeta_i (smallest I_i) at max_damping.
GainReport design_gains(const Mat3& inertia_B, const GainRequirements& req);
/// T_i and zeta_i of given gains.
GainReport analyse_gains(const Mat3& inertia_B, const PdGains& gains);

/// u = -K sigma_BR - P omega_BR_B.
inline Vec3 pd_torque(const PdGains& g, const TrackingError& e) {
  return eq::pd_torque<double>(g.K, g.P, e);
}

}  // namespace marsatt
