#include "marsatt/studies/overrides.hpp"

#include <fmt/format.h>

namespace marsatt::studies {

void Overrides::apply(Scenario& s) const {
  // A value from the command line replaces the file's: its line no longer says where it came from.
  auto set = [&s](auto& field, const auto& value, const char* key) {
    field = value;
    s.key_lines.erase(key);
  };
  if (!integrator.empty()) {
    if (integrator != s.integrator) s.method.reset();  // the file's method belonged to its integrator
    set(s.integrator, integrator, "integrator.kind");
  }
  if (!method.empty()) set(s.method, std::optional<std::string>(method), "integrator.method");
  if (!control.empty()) set(s.timing, control, "control.timing");
  if (rtol) set(s.rtol, *rtol, "integrator.rtol");
  if (atol) set(s.atol_sigma, *atol, "integrator.atol_sigma");
  if (atol) set(s.atol_omega_rad_s, *atol, "integrator.atol_omega_rad_s");
  if (atol_omega) set(s.atol_omega_rad_s, *atol_omega, "integrator.atol_omega_rad_s");
  if (dt) set(s.dt_s, *dt, "integrator.dt_s");
  if (!runs_two) check_applies({*integrator_from_name(s.integrator)});
  (void)s.simulation();
  if (!runs_two) (void)s.integrator_config();
}
void Overrides::check_applies(const std::vector<IntegratorKind>& kinds) const {
  bool fixed = false, adaptive = false, methods = false;
  std::string names;
  for (IntegratorKind k : kinds) {
    fixed = fixed || is_fixed_step(k);
    adaptive = adaptive || !is_fixed_step(k);
    methods = methods || !integrator_methods(k).empty();
    names += (names.empty() ? "" : " and ") + std::string(integrator_name(k));
  }
  auto only_for = [&names](bool given, const char* opt, const char* which) {
    if (given) throw InputError(fmt::format("{}: applies to {} only (this run uses {})", opt, which, names));
  };
  if (!adaptive) {
    only_for(rtol.has_value(), "--rtol", "--integrator cvode or arkode");
    only_for(atol.has_value(), "--atol", "--integrator cvode or arkode");
    only_for(atol_omega.has_value(), "--atol-omega", "--integrator cvode or arkode");
  }
  if (!fixed) only_for(dt.has_value(), "--dt", "--integrator rk4, erk or splitting");
  if (!methods) only_for(!method.empty(), "--method", "--integrator erk, cvode, arkode or splitting");
}

Scenario scenario_with(const std::string& path, const Overrides& o) {
  Scenario s = path.empty() ? Scenario{} : load_scenario(path);
  o.apply(s);
  return s;
}

}  // namespace marsatt::studies
