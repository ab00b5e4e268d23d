#include "marsatt/integrators.hpp"

namespace marsatt {

std::string_view integrator_name(IntegratorKind k) { return k == IntegratorKind::rk4 ? "rk4" : "cvode"; }

std::optional<IntegratorKind> integrator_from_name(std::string_view name) {
  if (name == "rk4") return IntegratorKind::rk4;
  if (name == "cvode") return IntegratorKind::cvode;
  return std::nullopt;
}

void IntegratorConfig::validate() const {
  if (kind == IntegratorKind::rk4) rk4.validate();
  else cvode.validate();
}

std::unique_ptr<Integrator> make_integrator(const IntegratorConfig& config, const RigidBody& body) {
  if (config.kind == IntegratorKind::rk4) return std::make_unique<Rk4Integrator>(body, config.rk4);
  return std::make_unique<CvodeIntegrator>(body, config.cvode);
}

}  // namespace marsatt
