#pragma once
// Choosing an integrator by name and settings.
#include <memory>
#include <optional>
#include <string_view>

#include "marsatt/cvode.hpp"
#include "marsatt/rk4.hpp"

namespace marsatt {

enum class IntegratorKind { rk4, cvode };
std::string_view integrator_name(IntegratorKind k);
std::optional<IntegratorKind> integrator_from_name(std::string_view name);

struct IntegratorConfig {
  IntegratorKind kind = IntegratorKind::rk4;
  Rk4Settings rk4;
  CvodeSettings cvode;
  void validate() const;
};

std::unique_ptr<Integrator> make_integrator(const IntegratorConfig& config, const RigidBody& body);

}  // namespace marsatt
