// Runs the built-in capstone mission through an installed marsatt (find_package(marsatt)) and
// prints its final state in the format `marsatt run` prints it, so the two can be compared.
#include <cstdio>

#include <marsatt/integrators.hpp>
#include <marsatt/simulation.hpp>

int main() {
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
