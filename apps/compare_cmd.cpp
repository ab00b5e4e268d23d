#include <fmt/format.h>

#include <cstdio>

#include "output.hpp"
#include "reports.hpp"

namespace marsatt::app {

int run_compare(const Scenario& scenario, const IntegratorConfig& first, const IntegratorConfig& second,
                const std::string& label, const std::string& csv_path) {
  const CompareResult c = compare_runs(scenario, first, second);
  warn_if_unresolved(c.first.stats.max_step_rotation_rad, std::string(integrator_name(first.kind)));
  warn_if_unresolved(c.second.stats.max_step_rotation_rad, std::string(integrator_name(second.kind)));
  if (!csv_path.empty()) write_file_atomically(csv_path, c.csv);
  std::string o = fmt::format("marsatt compare: {} ({} s, {} control)\n", label, scenario.final_time_s, scenario.timing);
  o += fmt::format("  {:<34} {:>24} {:>24}\n", "", c.first.name, c.second.name);
  auto row = [&](const std::string& what, const std::string& x, const std::string& y) {
    o += fmt::format("  {:<34} {:>24} {:>24}\n", what, x, y);
  };
  auto g = [](double v) { return fmt::format("{:.6g}", v); };
  const IntegratorStats &p = c.first.stats, &q = c.second.stats;
  row("relative energy change T(tf)/T(0)-1", g(c.first.energy_rel_change), g(c.second.energy_rel_change));
  row("relative |H| change", g(c.first.momentum_rel_change), g(c.second.momentum_rel_change));
  row("RHS evaluations", std::to_string(p.rhs_evals), std::to_string(q.rhs_evals));
  row("steps", std::to_string(p.steps), std::to_string(q.steps));
  row("restarts", std::to_string(p.restarts), std::to_string(q.restarts));
  row("MRP switches", std::to_string(p.mrp_switches), std::to_string(q.mrp_switches));
  row("wall time [ms]", fmt::format("{:.3f}", c.first.wall_s * 1e3), fmt::format("{:.3f}", c.second.wall_s * 1e3));
  o += fmt::format("  difference second - first ({} - {}) over {} samples:\n", c.second.name, c.first.name, c.samples);
  o += fmt::format("    attitude (principal angle): max {:.6g} rad, final {:.6g} rad\n", c.max_attitude_rad,
                   c.final_attitude_rad);
  o += fmt::format("    omega_BN_B:                 max {:.6g} rad/s, final {:.6g} rad/s\n", c.max_omega_rad_s,
                   c.final_omega_rad_s);
  if (!csv_path.empty()) o += fmt::format("  wrote {}\n", csv_path);
  std::fputs(o.c_str(), summary_stream());  // stderr when the CSV went to stdout
  return 0;
}

}  // namespace marsatt::app
