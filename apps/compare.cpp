#include "compare.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <iterator>
#include <tuple>

#include "marsatt/kinematics.hpp"
#include "output.hpp"

namespace marsatt::app {

namespace {

struct Timed {
  Recording result;
  double wall_s;
  std::string name;
};

Timed timed_run(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(ic, body);
  const auto t0 = std::chrono::steady_clock::now();
  Recording r = simulate_recorded(cfg, *integ);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {std::move(r), wall, ic.label()};
}

double rel(double a, double b) { return (b - a) / std::abs(a); }

}  // namespace

IntegratorConfig integrator_spec(Scenario scenario, const std::string& spec, const std::string& option) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (!integrator_from_name(kind))
    throw InputError(fmt::format("{}: \"{}\" is not an integrator (rk4, erk, cvode, arkode, splitting)", option, kind));
  if (kind != scenario.integrator) scenario.method.reset();  // the file's method belonged to its integrator
  scenario.integrator = kind;
  if (colon != std::string::npos) scenario.method = spec.substr(colon + 1);
  try {
    return scenario.integrator_config();
  } catch (const InputError& e) {
    throw InputError(option + " " + spec + ": " + e.what());
  }
}

CompareResult compare_runs(const Scenario& scenario, const IntegratorConfig& first, const IntegratorConfig& second) {
  const SimulationConfig cfg = scenario.simulation();
  const Timed rk = timed_run(cfg, first);  // both configurations were checked before either runs
  warn_if_unresolved(rk.result.stats.max_step_rotation_rad, std::string(integrator_name(first.kind)));
  const Timed cv = timed_run(cfg, second);
  warn_if_unresolved(cv.result.stats.max_step_rotation_rad, std::string(integrator_name(second.kind)));
  const auto& a = rk.result.samples;
  const auto& b = cv.result.samples;
  CompareResult c;
  c.first.name = rk.name;
  c.second.name = cv.name;
  c.csv = "t,attitude_difference_rad,omega_difference_rad_s,first_rel_energy_change,second_rel_energy_change\n";
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double angle = mrp_principal_angle(sub_mrp(b[i].x.head<3>(), a[i].x.head<3>()));
    const double dw = (b[i].x.tail<3>() - a[i].x.tail<3>()).norm();
    c.max_attitude_rad = std::max(c.max_attitude_rad, angle);
    c.max_omega_rad_s = std::max(c.max_omega_rad_s, dw);
    fmt::format_to(std::back_inserter(c.csv), "{},{},{},{},{}\n", a[i].t, angle, dw, rel(a[0].T, a[i].T), rel(b[0].T, b[i].T));
  }
  c.samples = static_cast<long long>(n);
  c.final_attitude_rad = mrp_principal_angle(sub_mrp(b[n - 1].x.head<3>(), a[n - 1].x.head<3>()));
  c.final_omega_rad_s = (b[n - 1].x.tail<3>() - a[n - 1].x.tail<3>()).norm();
  for (auto [side, t, r] : {std::tuple{&c.first, &rk, &a}, std::tuple{&c.second, &cv, &b}}) {
    side->energy_rel_change = rel(r->front().T, r->back().T);
    side->momentum_rel_change = rel(r->front().H_N.norm(), r->back().H_N.norm());
    side->stats = t->result.stats;
    side->wall_s = t->wall_s;
  }
  return c;
}

int run_compare(const Scenario& scenario, const IntegratorConfig& first, const IntegratorConfig& second,
                const std::string& label, const std::string& csv_path) {
  const CompareResult c = compare_runs(scenario, first, second);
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
