#pragma once
// Overrides of a scenario's integrator and control settings, as the command line's --integrator,
// --method, --dt, --rtol, --atol, --atol-omega and --control give them (and the Python module's
// keyword arguments): one set of rules for both.
#include <optional>
#include <string>
#include <vector>

#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

// Command-line overrides of the scenario's integrator and control settings.
struct Overrides {
  std::string integrator, method, control;
  std::optional<double> rtol, atol, atol_omega, dt;
  bool runs_two = false;  // compare: --first/--second choose (with their methods), the settings apply to either

  /// Applies the overrides and checks the result; throws InputError naming the option or key.
  void apply(Scenario& s) const;
  /// An option that none of the integrators that run uses is a mistake to report, not to drop
  /// silently (a user who typed --rtol 1e-12 believes the run was at 1e-12).
  void check_applies(const std::vector<IntegratorKind>& kinds) const;
};

/// The scenario at path (empty: the built-in mission) with the overrides applied.
Scenario scenario_with(const std::string& path, const Overrides& o);

}  // namespace marsatt::studies
