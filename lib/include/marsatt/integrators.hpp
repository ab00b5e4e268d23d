#pragma once
// The integrator family and the one factory that knows their names: rk4 (the course's
// reference), erk (native fixed-step RK on SUNDIALS' tables), cvode and arkode (SUNDIALS,
// error-controlled), splitting (Lie-Poisson, structure-preserving). Adding one: a header and source in integrators/, this factory, a test.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "marsatt/integrators/arkode.hpp"
#include "marsatt/integrators/cvode.hpp"
#include "marsatt/integrators/erk.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/integrators/splitting.hpp"

namespace marsatt {

enum class IntegratorKind { rk4, erk, cvode, arkode, splitting };
inline constexpr IntegratorKind kAllIntegrators[] = {IntegratorKind::rk4, IntegratorKind::erk, IntegratorKind::cvode,
                                                     IntegratorKind::arkode, IntegratorKind::splitting};
std::string_view integrator_name(IntegratorKind k);
std::optional<IntegratorKind> integrator_from_name(std::string_view name);
/// The methods --method chooses among for this integrator (empty for rk4).
std::vector<std::string> integrator_methods(IntegratorKind k);
/// Whether the integrator takes a fixed step dt (rk4, erk, splitting) or tolerances (cvode, arkode).
inline bool is_fixed_step(IntegratorKind k) {
  return k == IntegratorKind::rk4 || k == IntegratorKind::erk || k == IntegratorKind::splitting;
}
/// Whether it evaluates a continuous law inside its steps (splitting takes held torques only).
inline bool takes_continuous_law(IntegratorKind k) { return k != IntegratorKind::splitting; }

struct IntegratorConfig {
  IntegratorKind kind = IntegratorKind::rk4;
  Rk4Settings rk4;
  ErkSettings erk;
  CvodeSettings cvode;
  ArkodeSettings arkode;
  SplittingSettings splitting;
  void validate() const;
  /// The chosen integrator's method name ("adams", "verner6"; "" for rk4).
  std::string method() const;
  /// "rk4 dt=1s", "erk verner6 dt=1s", "cvode adams rtol=1e-10", for reports.
  std::string label() const;
};

std::unique_ptr<Integrator> make_integrator(const IntegratorConfig& config, const RigidBody& body);

}  // namespace marsatt
