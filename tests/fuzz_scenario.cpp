// libFuzzer target for the scenario loader and the propagators behind it: every input either
// loads or gives a clear InputError; a loaded scenario dumps and reloads to the same text, and a
// short run of it either finishes with finite numbers or stops with a runtime error that says
// what went wrong (a numerical fault, a CVODE failure). Anything else (a crash, another
// exception, a sanitizer report, a leak, a hang) is a finding.
// Build and run: scripts/fuzz [SECONDS]
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "marsatt/simulation.hpp"
#include "marsatt/studies/scenario.hpp"

namespace {

// The scenario's run, shortened so that one input costs milliseconds: at most 20 control
// periods and 2000 fixed steps (rk4, erk, splitting), and a step budget of 20 000 (cvode, arkode).
void short_run(const marsatt::studies::Scenario& s) {
  marsatt::SimulationConfig cfg = s.simulation();
  marsatt::IntegratorConfig ic = s.integrator_config();
  cfg.final_time_s = std::min({cfg.final_time_s, 20.0 * cfg.control_period_s, 2000.0 * ic.rk4.dt_s});
  ic.cvode.max_total_steps = std::min(ic.cvode.max_total_steps, 20000LL);
  ic.arkode.max_total_steps = std::min(ic.arkode.max_total_steps, 20000LL);
  const marsatt::RigidBody body(cfg.inertia_B);
  auto integ = marsatt::make_integrator(ic, body);
  const marsatt::Recording r = marsatt::simulate_recorded(cfg, *integ);
  for (const marsatt::Sample& x : r.samples)  // what a run returns is finite (else it throws)
    if (!x.x.allFinite() || !x.u_B.allFinite()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  marsatt::studies::Scenario s;
  try {
    s = marsatt::studies::parse_scenario(text, "fuzz.toml");
  } catch (const marsatt::studies::InputError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();  // an error must say something
    return 0;
  }
  // a loaded scenario must also dump and reload to the same text
  const std::string dumped = marsatt::studies::dump_scenario(s);
  if (marsatt::studies::dump_scenario(marsatt::studies::parse_scenario(dumped, "dump.toml")) != dumped) __builtin_trap();
  try {
    short_run(s);
  } catch (const std::runtime_error& e) {  // numerical faults and solver failures name themselves
    if (std::string(e.what()).empty()) __builtin_trap();
  }
  return 0;
}
