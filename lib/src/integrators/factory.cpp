#include <fmt/format.h>

#include "marsatt/errors.hpp"
#include "marsatt/integrators.hpp"

namespace marsatt {

std::string_view integrator_name(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::rk4: return "rk4";
    case IntegratorKind::erk: return "erk";
    case IntegratorKind::cvode: return "cvode";
    case IntegratorKind::arkode: return "arkode";
    case IntegratorKind::splitting: return "splitting";
  }
  return "?";
}

std::optional<IntegratorKind> integrator_from_name(std::string_view name) {
  for (IntegratorKind k : kAllIntegrators)
    if (name == integrator_name(k)) return k;
  return std::nullopt;
}

std::vector<std::string> integrator_methods(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::rk4: return {};
    case IntegratorKind::cvode: return {"adams", "bdf"};
    case IntegratorKind::erk:
    case IntegratorKind::arkode: return {"dopri5", "verner6", "fehlberg8"};
    case IntegratorKind::splitting: return {"lp2", "lp4", "exact"};
  }
  return {};
}

void IntegratorConfig::validate() const {
  switch (kind) {
    case IntegratorKind::rk4: rk4.validate(); break;
    case IntegratorKind::erk: erk.validate(); break;
    case IntegratorKind::cvode: cvode.validate(); break;
    case IntegratorKind::arkode: arkode.validate(); break;
    case IntegratorKind::splitting: splitting.validate(); break;
  }
}

std::string IntegratorConfig::method() const {
  switch (kind) {
    case IntegratorKind::rk4: return "";
    case IntegratorKind::erk: return std::string(erk_method_name(erk.method));
    case IntegratorKind::cvode: return std::string(method_name(cvode.method));
    case IntegratorKind::arkode: return std::string(erk_method_name(arkode.method));
    case IntegratorKind::splitting: return std::string(splitting_method_name(splitting.method));
  }
  return "";
}

std::string IntegratorConfig::label() const {
  switch (kind) {
    case IntegratorKind::rk4: return fmt::format("rk4 dt={}s", rk4.dt_s);
    case IntegratorKind::erk: return fmt::format("erk {} dt={}s", method(), erk.dt_s);
    case IntegratorKind::cvode: return fmt::format("cvode {} rtol={}", method(), cvode.rtol);
    case IntegratorKind::arkode:
      return arkode.fixed_step_s > 0.0 ? fmt::format("arkode {} h={}s", method(), arkode.fixed_step_s)
                                       : fmt::format("arkode {} rtol={}", method(), arkode.rtol);
    case IntegratorKind::splitting: return fmt::format("splitting {} dt={}s", method(), splitting.dt_s);
  }
  return "";
}

std::unique_ptr<Integrator> make_integrator(const IntegratorConfig& config, const RigidBody& body) {
  switch (config.kind) {
    case IntegratorKind::rk4: return std::make_unique<Rk4Integrator>(body, config.rk4);
    case IntegratorKind::erk: return std::make_unique<ErkIntegrator>(body, config.erk);
#ifdef MARSATT_NO_SUNDIALS
    case IntegratorKind::cvode:
    case IntegratorKind::arkode:
      throw InvalidSetting("integrator.kind", fmt::format("{} needs SUNDIALS, which this build (the web page's) does not "
                                                         "have: rk4, erk and splitting run here",
                                                         integrator_name(config.kind)));
#else
    case IntegratorKind::cvode: return std::make_unique<CvodeIntegrator>(body, config.cvode);
    case IntegratorKind::arkode: return std::make_unique<ArkodeIntegrator>(body, config.arkode);
#endif
    case IntegratorKind::splitting: return std::make_unique<SplittingIntegrator>(body, config.splitting);
  }
  return nullptr;
}

}  // namespace marsatt
