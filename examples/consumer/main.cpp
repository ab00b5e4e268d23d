// A program that uses an installed marsatt (find_package(marsatt)): the physics core and the
// studies library, as someone's own C++ would.
//   consumer                                   the built-in mission's final state, printed as
//                                              `marsatt run` prints it (the two are compared)
//   consumer SCENARIO SWEEP TRAJECTORY OUT     loads a TOML scenario, runs the sweep spec SWEEP
//                                              and writes its CSV to OUT (as `marsatt sweep --out`,
//                                              its provenance comments first),
//                                              then validates TRAJECTORY (a CSV of t, sigma_BN_i)
//                                              against the scenario and prints the verdict
#include <cstdio>
#include <fstream>

#include <marsatt/integrators.hpp>
#include <marsatt/simulation.hpp>
#include <marsatt/studies/scenario.hpp>
#include <marsatt/studies/sweep_runner.hpp>
#include <marsatt/studies/sweep_summary.hpp>
#include <marsatt/studies/validate.hpp>

namespace {

int mission() {
  const marsatt::SimulationConfig cfg;  // the capstone mission: 6500 s, RK4-ready, PD control
  const marsatt::RigidBody body(cfg.inertia_B);
  auto integ = marsatt::make_integrator(marsatt::IntegratorConfig{}, body);  // RK4, dt = 1 s
  const marsatt::SimulationResult r = marsatt::simulate(cfg, *integ);
  const marsatt::Vec3 s = r.last.x.head<3>(), w = r.last.x.tail<3>();
  std::printf("final t = %g s: mode %s, pointing error %.6g deg\n", r.last.t,
              std::string(marsatt::mode_name(r.last.mode)).c_str(), r.last.pointing_error_deg);
  std::printf("    sigma_BN   = (%+.9f, %+.9f, %+.9f)\n", s[0], s[1], s[2]);
  std::printf("    omega_BN_B = (%+.9f, %+.9f, %+.9f) rad/s\n", w[0], w[1], w[2]);
  std::printf("%lld mode intervals, %lld RK4 steps\n", static_cast<long long>(r.mode_switches.size()),
              r.stats.steps);
  return 0;
}

int studies(const char* scenario_path, const char* sweep_path, const char* trajectory_path, const char* out_path) {
  namespace st = marsatt::studies;
  const st::Scenario scenario = st::load_scenario(scenario_path);
  std::printf("scenario %s: %g s, integrator %s, dt %g s\n", scenario_path, scenario.final_time_s,
              scenario.integrator.c_str(), scenario.dt_s);

  const st::SweepSpec spec = st::load_sweep(sweep_path);
  std::vector<long long> all(static_cast<std::size_t>(spec.total_cases()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<long long>(i);
  const std::vector<st::CaseResult> results = st::run_cases(spec, std::nullopt, all, 2);
  std::ofstream(out_path) << st::sweep_provenance(spec, std::nullopt) << st::sweep_csv(spec, results, false);
  std::printf("sweep %s: %zu cases\n%s", sweep_path, results.size(), st::sweep_summary(spec, results, false).c_str());

  const st::Trajectory theirs = st::read_trajectory(trajectory_path, {}, scenario);
  const st::Validation v = st::validate(scenario, theirs, scenario.dt_s);
  std::printf("validate %s: %s\n", trajectory_path, v.verdict_text().c_str());
  return v.consistent ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 1) return mission();
  if (argc != 5) {
    std::fprintf(stderr, "usage: consumer [SCENARIO SWEEP TRAJECTORY OUT]\n");
    return 2;
  }
  try {
    return studies(argv[1], argv[2], argv[3], argv[4]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
