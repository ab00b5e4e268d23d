#include "compare.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "marsatt/kinematics.hpp"
#include "output.hpp"

namespace marsatt::app {

namespace {

struct Timed {
  SimulationResult result;
  double wall_s;
  std::string name;
};

// The scenario's integrator settings for one kind, validated (the error names the key).
IntegratorConfig config_for(Scenario scenario, const char* kind) {
  scenario.integrator = kind;
  return scenario.integrator_config();
}

Timed timed_run(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  const IntegratorKind kind = ic.kind;
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(ic, body);
  const auto t0 = std::chrono::steady_clock::now();
  SimulationResult r = simulate(cfg, *integ);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string name = kind == IntegratorKind::rk4
                               ? fmt::format("rk4 dt={}s", ic.rk4.dt_s)
                               : fmt::format("cvode {} rtol={}", method_name(ic.cvode.method), ic.cvode.rtol);
  return {std::move(r), wall, name};
}

double rel(double a, double b) { return (b - a) / std::abs(a); }

}  // namespace

int run_compare(const Scenario& scenario, const std::string& label, const std::string& csv_path) {
  const SimulationConfig cfg = scenario.simulation();
  const IntegratorConfig rk4_config = config_for(scenario, "rk4");  // both checked before either runs
  const IntegratorConfig cvode_config = config_for(scenario, "cvode");
  const Timed rk = timed_run(cfg, rk4_config);
  warn_if_unresolved(rk.result.stats.max_step_rotation_rad);
  const Timed cv = timed_run(cfg, cvode_config);
  const auto& a = rk.result.samples;
  const auto& b = cv.result.samples;
  double max_angle = 0.0, max_domega = 0.0;
  std::string csv = "t,attitude_difference_rad,omega_difference_rad_s,rk4_rel_energy_change,cvode_rel_energy_change\n";
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = mrp_principal_angle(sub_mrp(b[i].x.head<3>(), a[i].x.head<3>()));
    const double dw = (b[i].x.tail<3>() - a[i].x.tail<3>()).norm();
    max_angle = std::max(max_angle, angle);
    max_domega = std::max(max_domega, dw);
    csv += fmt::format("{},{},{},{},{}\n", a[i].t, angle, dw, rel(a[0].T, a[i].T), rel(b[0].T, b[i].T));
  }
  if (!csv_path.empty()) write_file_atomically(csv_path, csv);

  const double final_angle = mrp_principal_angle(sub_mrp(b[n - 1].x.head<3>(), a[n - 1].x.head<3>()));
  const double final_domega = (b[n - 1].x.tail<3>() - a[n - 1].x.tail<3>()).norm();
  std::string o = fmt::format("marsatt compare: {} ({} s, {} control)\n", label, cfg.final_time_s, scenario.timing);
  o += fmt::format("  {:<34} {:>22} {:>22}\n", "", rk.name, cv.name);
  auto row = [&](const std::string& what, const std::string& x, const std::string& y) {
    o += fmt::format("  {:<34} {:>22} {:>22}\n", what, x, y);
  };
  auto g = [](double v) { return fmt::format("{:.6g}", v); };
  row("relative energy change T(tf)/T(0)-1", g(rel(a.front().T, a.back().T)), g(rel(b.front().T, b.back().T)));
  row("relative |H| change", g(rel(a.front().H_N.norm(), a.back().H_N.norm())),
      g(rel(b.front().H_N.norm(), b.back().H_N.norm())));
  row("RHS evaluations", std::to_string(rk.result.stats.rhs_evals), std::to_string(cv.result.stats.rhs_evals));
  row("steps", std::to_string(rk.result.stats.steps), std::to_string(cv.result.stats.steps));
  row("restarts", std::to_string(rk.result.stats.restarts), std::to_string(cv.result.stats.restarts));
  row("MRP switches", std::to_string(rk.result.stats.mrp_switches), std::to_string(cv.result.stats.mrp_switches));
  row("wall time [ms]", fmt::format("{:.3f}", rk.wall_s * 1e3), fmt::format("{:.3f}", cv.wall_s * 1e3));
  o += fmt::format("  difference CVODE - RK4 over {} samples:\n", n);
  o += fmt::format("    attitude (principal angle): max {:.6g} rad, final {:.6g} rad\n", max_angle, final_angle);
  o += fmt::format("    omega_BN_B:                 max {:.6g} rad/s, final {:.6g} rad/s\n", max_domega, final_domega);
  if (!csv_path.empty()) o += fmt::format("  wrote {}\n", csv_path);
  std::fputs(o.c_str(), stdout);
  return 0;
}

}  // namespace marsatt::app
