#pragma once
// marsatt compare: two integrators on one scenario, side by side.
#include <string>

#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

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

}  // namespace marsatt::studies
