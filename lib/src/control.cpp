#include "marsatt/control.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "marsatt/errors.hpp"

namespace marsatt {

void GainRequirements::validate() const {
  if (!(std::isfinite(max_decay_time_s) && max_decay_time_s > 0.0))
    throw InvalidSetting("max_decay_time_s", "max_decay_time_s must be a finite number > 0");
  if (!(std::isfinite(max_damping) && max_damping > 0.0))
    throw InvalidSetting("max_damping", "max_damping must be a finite number > 0");
}

namespace {
Vec3 principal_inertias(const Mat3& inertia_B) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_B, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0))
    throw InvalidSetting("inertia_B", "inertia must be symmetric positive definite");
  return eig.eigenvalues();
}
}  // namespace

GainReport analyse_gains(const Mat3& inertia_B, const PdGains& gains) {
  if (!(gains.K > 0.0 && gains.P > 0.0 && std::isfinite(gains.K) && std::isfinite(gains.P)))
    throw InvalidSetting("gains", "gains K and P must be finite numbers > 0");
  GainReport r;
  r.gains = gains;
  r.principal_inertia = principal_inertias(inertia_B);
  for (int i = 0; i < 3; ++i) {
    r.decay_time_s[i] = 2.0 * r.principal_inertia[i] / gains.P;
    r.damping[i] = gains.P / std::sqrt(gains.K * r.principal_inertia[i]);
  }
  return r;
}

GainReport design_gains(const Mat3& inertia_B, const GainRequirements& req) {
  req.validate();
  const Vec3 I = principal_inertias(inertia_B);
  PdGains g;
  g.P = 2.0 * I.maxCoeff() / req.max_decay_time_s;
  g.K = g.P * g.P / (req.max_damping * req.max_damping * I.minCoeff());
  return analyse_gains(inertia_B, g);
}

}  // namespace marsatt
