// Work-precision: error against RHS evaluations and wall time for RK4 and CVODE sweeps, on
// the torque-free run (error against the exact solution) and the sampled-control mission
// (error against the tightest CVODE run; every control change forces a restart).
#include <cmath>
#include <vector>

#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/simulation.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::study;

namespace {
struct Point {
  std::string problem, integrator;
  double setting, error, wall;
  long long rhs;
};

double max_attitude_error(const SimulationResult& a, const SimulationResult& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i)
    e = std::max(e, mrp_principal_angle(sub_mrp(a.samples[i].x.head<3>(), b.samples[i].x.head<3>())));
  return e;
}
}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv, "work_precision: error against work for RK4 and CVODE");
  const double tf = args.quick ? 650.0 : 6500.0;
  const std::vector<double> dts = args.quick ? std::vector<double>{1.0, 0.5} : std::vector<double>{2.0, 1.0, 0.5, 0.25, 0.125, 0.0625};
  const std::vector<double> rtols = args.quick ? std::vector<double>{1e-8, 1e-10}
                                               : std::vector<double>{1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13};
  SimulationConfig free_cfg;
  free_cfg.law = ControlLaw::none;
  free_cfg.final_time_s = tf;
  free_cfg.output_interval_s = 10.0;
  free_cfg.control_period_s = 10.0;  // torque-free: no control updates; let RK4 take steps up to 2 s
  SimulationConfig mission = free_cfg;
  mission.law = ControlLaw::pd;
  mission.control_period_s = 1.0;  // the course's 1 s sampled control
  const RigidBody body(free_cfg.inertia_B);
  const EulerPoinsot exact(free_cfg.inertia_B, free_cfg.x0);

  std::vector<double> mission_dts;  // RK4 cannot step over a control update
  for (double dt : dts)
    if (dt <= mission.control_period_s) mission_dts.push_back(dt);
  std::vector<Point> pts;
  // torque-free: against the exact solution at every sample
  for (const auto& [ic, setting] : sweep(dts, rtols)) {
    auto integ = make_integrator(ic, body);
    const auto t0 = std::chrono::steady_clock::now();
    const SimulationResult r = simulate(free_cfg, *integ);
    const double wall = seconds_since(t0);
    double e = 0.0;
    for (const Sample& s : r.samples) e = std::max(e, mrp_principal_angle(sub_mrp(s.x.head<3>(), exact.state(s.t).head<3>())));
    pts.push_back({"torque_free", integ->name(), setting, e, wall, r.stats.rhs_evals});
    progress(fmt::format("torque-free {} {}: error {:.3g} rad, {} RHS", integ->name(), g(setting), e, r.stats.rhs_evals));
  }
  // mission: against the tightest CVODE run
  IntegratorConfig ref_ic;
  ref_ic.kind = IntegratorKind::cvode;
  ref_ic.cvode.rtol = 1e-14;
  auto ref_integ = make_integrator(ref_ic, body);
  const SimulationResult ref = simulate(mission, *ref_integ);
  for (const auto& [ic, setting] : sweep(mission_dts, rtols)) {
    auto integ = make_integrator(ic, body);
    const auto t0 = std::chrono::steady_clock::now();
    const SimulationResult r = simulate(mission, *integ);
    const double wall = seconds_since(t0);
    const double e = max_attitude_error(r, ref);
    pts.push_back({"mission", integ->name(), setting, e, wall, r.stats.rhs_evals});
    progress(fmt::format("mission {} {}: error {:.3g} rad, {} RHS, {} restarts", integ->name(), g(setting), e,
                         r.stats.rhs_evals, r.stats.restarts));
  }
  std::string csv = "problem,integrator,setting,attitude_error_rad,rhs_evals,wall_s\n";
  std::string md = "| problem | integrator | setting | max attitude error [rad] | RHS evals | wall [s] |\n|---|---|---|---|---|---|\n";
  for (const Point& p : pts) {
    csv += fmt::format("{},{},{},{},{},{}\n", p.problem, p.integrator, g(p.setting), g(p.error), p.rhs, g(p.wall));
    md += fmt::format("| {} | {} | {} | {:.3g} | {} | {:.4f} |\n", p.problem, p.integrator,
                      setting_label(*integrator_from_name(p.integrator), p.setting),
                      p.error, p.rhs, p.wall);
  }
  write(args, "work_precision.csv", csv);
  std::string script = R"(set terminal pngcairo size 1100,900 font ',10'
set output @OUT@
set datafile separator ','
set multiplot layout 2,2 title 'Work-precision (torque-free: vs exact; mission: vs CVODE rtol 1e-14)'
set logscale xy
set format y '%g'
set grid
set ylabel 'max attitude error [rad]'
)";
  for (const char* problem : {"torque_free", "mission"})
    for (const auto& [col, label] : {std::pair{"5", "RHS evaluations"}, std::pair{"6", "wall time [s]"}})
      script += fmt::format("set title '{}'\nset xlabel '{}'\nplot {} skip 1 u (strcol(1) eq '{}' && strcol(2) eq 'rk4' ? ${} : 1/0):4 w lp pt 7 t 'rk4 (dt)', "
                            "'' skip 1 u (strcol(1) eq '{}' && strcol(2) eq 'cvode' ? ${} : 1/0):4 w lp pt 5 t 'cvode (rtol)'\n",
                            problem, label, app::gnuplot_quoted(args.out_dir + "/work_precision.csv"), problem, col,
                            problem, col);
  script += "unset multiplot\n";
  plot(args, "work_precision.png", script);
  write(args, "work_precision.md", fmt::format("### Work-precision\n\n{} s runs, attitude error as the maximum principal angle over "
        "samples every 10 s (`build/benchmarks/study_work_precision`). Machine: {}.\n\n{}\n![work-precision](results/work_precision.png)\n",
        g(tf), machine(), md));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "work_precision: error: %s\n", e.what());
  return 1;
}
