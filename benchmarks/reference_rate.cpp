// Reference-rate numerics: the GMO frame's rate by forward and central differences of [RcN]
// against the closed form, and their effect on closed-loop GMO pointing for RK4 and CVODE.
#include <cmath>
#include <map>
#include <vector>

#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/simulation.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::study;

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv, "reference_rate: finite-difference GMO-frame rates against the closed form");
  const MissionGeometry geo{capstone_lmo(), capstone_gmo()};
  std::vector<double> hs;
  for (double e = -8.0; e <= 1.0 + 1e-9; e += args.quick ? 1.0 : 0.5) hs.push_back(std::pow(10.0, e));
  const double dt_sample = args.quick ? 100.0 : 10.0;

  std::string csv = "method,h_s,max_abs_error_rad_s\n";
  std::map<std::pair<RateMethod, double>, double> rate_error;
  for (const RateMethod method : {RateMethod::forward, RateMethod::central})
    for (double h : hs) {
      double e = 0.0;
      for (double t = 0.0; t <= 6500.0; t += dt_sample)
        e = std::max(e, (gmo_reference(geo.lmo, geo.gmo, t, method, h).omega_RN_N -
                         gmo_reference(geo.lmo, geo.gmo, t).omega_RN_N).cwiseAbs().maxCoeff());
      csv += fmt::format("{},{},{}\n", rate_method_name(method), g(h), g(e));
      rate_error[{method, h}] = e;
    }
  write(args, "reference_rate.csv", csv);
  // Truncation dominates at h = 0.1 .. 1 s: the central difference falls as h^2, the forward as h.
  Checks checks;
  checks.within(rate_error[{RateMethod::central, 1.0}] / rate_error[{RateMethod::central, 0.1}], 70, 130,
                "central-difference rate error ratio h 1 s / 0.1 s (order 2: 100)");
  checks.within(rate_error[{RateMethod::forward, 1.0}] / rate_error[{RateMethod::forward, 0.1}], 7, 13,
                "forward-difference rate error ratio h 1 s / 0.1 s (order 1: 10)");
  plot(args, "reference_rate.png", fmt::format(R"(set terminal pngcairo size 900,600 font ',10'
set output @OUT@
set datafile separator ','
set title 'GMO-frame rate: finite differences against the closed form (max over the 6500 s mission)'
set logscale xy
set format xy '%g'
set grid
set xlabel 'h [s]'
set ylabel 'max |error| [rad/s]'
plot {0} skip 1 u (strcol(1) eq 'forward' ? $2 : 1/0):3 w lp pt 7 t 'forward (O(h) + O(eps/h))', \
     '' skip 1 u (strcol(1) eq 'central' ? $2 : 1/0):3 w lp pt 5 t 'central (O(h^2) + O(eps/h))'
)", quoted(args.out_dir + "/reference_rate.csv")));

  // Closed loop: GMO pointing alone for 400 s (Task 10), each rate method, RK4 and CVODE.
  SimulationConfig cfg;
  cfg.fixed_mode = Mode::gmo;
  cfg.final_time_s = 400.0;
  cfg.output_interval_s = 400.0;
  const RigidBody body(cfg.inertia_B);
  std::vector<std::pair<RateMethod, double>> methods = {{RateMethod::closed_form, 0.0}};
  for (double h : args.quick ? std::vector<double>{1e-3, 1.0} : std::vector<double>{1e-7, 1e-5, 1e-3, 1e-1, 1.0, 10.0}) {
    methods.push_back({RateMethod::forward, h});
    methods.push_back({RateMethod::central, h});
  }
  std::string loop = "rate_method,h_s,integrator,method,sigma_diff_400,rhs_evals\n";
  std::string md = "| rate method | h [s] | integrator | \\|Δσ(400 s)\\| vs closed form | RHS evals |\n|---|---|---|---|---|\n";
  for (const IntegratorConfig& ic :
       {make_config(IntegratorKind::rk4, "", 1.0), make_config(IntegratorKind::erk, "verner6", 1.0),
        make_config(IntegratorKind::erk, "fehlberg8", 1.0), make_config(IntegratorKind::cvode, "adams", 1e-12),
        make_config(IntegratorKind::arkode, "dopri5", 1e-12)}) {
    auto integ = make_integrator(ic, body);
    Vec3 sigma_closed = Vec3::Zero();
    for (const auto& [method, h] : methods) {
      const std::string_view name = rate_method_name(method);
      SimulationConfig c = cfg;
      c.geometry.gmo_rate = method;
      c.geometry.gmo_rate_h_s = h > 0 ? h : 1e-3;
      const SimulationResult r = simulate(c, *integ);
      const Vec3 s = r.last.x.head<3>();
      if (method == RateMethod::closed_form) sigma_closed = s;
      const double d = (s - sigma_closed).cwiseAbs().maxCoeff();
      loop += fmt::format("{},{},{},{},{},{}\n", name, g(h), integ->name(), ic.method(), g(d), r.stats.rhs_evals);
      md += fmt::format("| {} | {} | {} | {:.3g} | {} |\n", name, h > 0 ? g(h) : "-", ic.label(), d, r.stats.rhs_evals);
    }
    progress(fmt::format("closed loop with {} done", ic.label()));
  }
  write(args, "reference_rate_closed_loop.csv", loop);
  write(args, "reference_rate.md", fmt::format("### Reference-rate numerics (GMO frame)\n\nMaximum error of the "
        "finite-difference rate over the mission, sampled every {} s (`build/benchmarks/study_reference_rate`); "
        "the closed-loop table runs GMO pointing alone for 400 s (Task 10) with each rate. Machine: {}.\n\n"
        "![reference rate](results/reference_rate.png)\n\n{}", g(dt_sample), machine(), md));
  return checks.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "reference_rate: error: %s\n", e.what());
  return 1;
}
