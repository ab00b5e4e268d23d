#pragma once
// marsatt compare: two integrators on one scenario, side by side.
#include <string>

#include "scenario.hpp"

namespace marsatt::app {

/// The scenario's integrator settings for "KIND[:METHOD]" (rk4, erk:fehlberg8, cvode:bdf),
/// validated; option names the command-line option for messages. Throws InputError.
IntegratorConfig integrator_spec(Scenario scenario, const std::string& spec, const std::string& option);

/// What compare measures: each run's invariants, work and wall time, and their difference.
struct CompareSide {
  std::string name;
  double energy_rel_change = 0.0, momentum_rel_change = 0.0, wall_s = 0.0;
  IntegratorStats stats;
};
struct CompareResult {
  CompareSide first, second;
  long long samples = 0;
  double max_attitude_rad = 0.0, final_attitude_rad = 0.0, max_omega_rad_s = 0.0, final_omega_rad_s = 0.0;
  std::string csv;  ///< the difference over time, as `compare --out` writes it
};
CompareResult compare_runs(const Scenario& scenario, const IntegratorConfig& first, const IntegratorConfig& second);

/// Runs both on the scenario, prints the table, writes the difference CSV when csv_path is set.
int run_compare(const Scenario& scenario, const IntegratorConfig& first, const IntegratorConfig& second,
                const std::string& label, const std::string& csv_path);

}  // namespace marsatt::app
