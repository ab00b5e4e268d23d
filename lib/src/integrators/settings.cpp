// cvode's and arkode's settings: their names, defaults and checks. No SUNDIALS here, so that a
// build without it (the web page's) reads and checks them the same way, then refuses to run them.
#include "settings.hpp"

#include <cmath>
#include <cstdio>

#include "marsatt/errors.hpp"
#include "marsatt/integrators/arkode.hpp"
#include "marsatt/integrators/cvode.hpp"

namespace marsatt {

using sundials::number;

namespace sundials {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void validate_tolerances(const std::string& prefix, double rtol, const std::optional<double>& atol_sigma,
                         const std::optional<double>& atol_omega) {
  if (!(std::isfinite(rtol) && rtol > 0.0 && rtol < 1.0))
    throw InvalidSetting(prefix + ".rtol", prefix + " rtol must be in (0, 1), got " + number(rtol));
  // Below ~100 unit roundoffs the solvers cannot meet a relative tolerance (TOO_MUCH_ACC or
  // failed error tests); refuse it up front.
  if (rtol < 1e-14)
    throw InvalidSetting(prefix + ".rtol", prefix + " rtol must be >= 1e-14 (about 100 unit roundoffs), got " + number(rtol));
  if (atol_sigma && !(std::isfinite(*atol_sigma) && *atol_sigma > 0.0))
    throw InvalidSetting(prefix + ".atol_sigma", prefix + " atol_sigma must be a finite number > 0");
  if (atol_omega && !(std::isfinite(*atol_omega) && *atol_omega > 0.0))
    throw InvalidSetting(prefix + ".atol_omega", prefix + " atol_omega must be a finite number > 0");
}

}  // namespace sundials

std::string_view method_name(CvodeMethod m) { return m == CvodeMethod::adams ? "adams" : "bdf"; }

std::optional<CvodeMethod> method_from_name(std::string_view name) {
  if (name == "adams") return CvodeMethod::adams;
  if (name == "bdf") return CvodeMethod::bdf;
  return std::nullopt;
}

double CvodeSettings::atol_sigma_value() const { return atol_sigma.value_or(sundials::default_atol_sigma(rtol)); }
double CvodeSettings::atol_omega_value() const { return atol_omega.value_or(sundials::default_atol_omega(rtol)); }

void CvodeSettings::validate() const {
  auto bad = [](const char* setting, const std::string& what) { throw InvalidSetting(setting, what); };
  sundials::validate_tolerances("cvode", rtol, atol_sigma, atol_omega);
  if (max_steps < 1) bad("cvode.max_steps", "cvode max_steps must be >= 1");
  if (max_total_steps < 1) bad("cvode.max_total_steps", "cvode max_total_steps must be >= 1");
  const int order_limit = method == CvodeMethod::adams ? 12 : 5;
  if (max_order < 0 || max_order > order_limit)
    bad("cvode.max_order", "cvode max_order must be in 1.." + std::to_string(order_limit) + " for " +
                               std::string(method_name(method)) + " (0: the maximum)");
  if (!(std::isfinite(max_step_s) && max_step_s >= 0.0))
    bad("cvode.max_step_s", "cvode max_step must be a finite number >= 0");
}

double ArkodeSettings::atol_sigma_value() const { return atol_sigma.value_or(sundials::default_atol_sigma(rtol)); }
double ArkodeSettings::atol_omega_value() const { return atol_omega.value_or(sundials::default_atol_omega(rtol)); }

void ArkodeSettings::validate() const {
  auto bad = [](const char* setting, const std::string& what) { throw InvalidSetting(setting, what); };
  sundials::validate_tolerances("arkode", rtol, atol_sigma, atol_omega);
  if (max_steps < 1) bad("arkode.max_steps", "arkode max_steps must be >= 1");
  if (max_total_steps < 1) bad("arkode.max_total_steps", "arkode max_total_steps must be >= 1");
  if (!(std::isfinite(max_step_s) && max_step_s >= 0.0))
    bad("arkode.max_step_s", "arkode max_step must be a finite number >= 0");
  if (!(std::isfinite(fixed_step_s) && fixed_step_s >= 0.0))
    bad("arkode.fixed_step_s", "arkode fixed_step must be a finite number >= 0");
}

}  // namespace marsatt
