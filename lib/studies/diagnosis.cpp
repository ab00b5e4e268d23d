// marsatt validate, the diagnosis: each known slip of the course's problem run as RK4 at their
// dt, its parameter (a finite-difference h, a step) fitted, and the one that explains their data.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>

#include "validate_runs.hpp"

namespace marsatt::studies {

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = {"mu-rates",       "stagewise-control", "gmo-backward-fd",
                                                 "gmo-forward-fd", "gmo-central-fd",    "gmo-dr-reversed",
                                                 "no-mrp-switch",  "rk4-step"};
  return names;
}

Scenario with_variant(Scenario s, const std::string& name, double parameter) {
  if (name == "mu-rates") s.orbit_rates = "from_mu";
  else if (name == "stagewise-control") s.timing = "stagewise";
  else if (name == "gmo-backward-fd") s.gmo_rate = "backward", s.gmo_rate_h_s = parameter;
  else if (name == "gmo-forward-fd") s.gmo_rate = "forward", s.gmo_rate_h_s = parameter;
  else if (name == "gmo-central-fd") s.gmo_rate = "central", s.gmo_rate_h_s = parameter;
  else if (name == "gmo-dr-reversed") s.gmo_dr = "lmo_minus_gmo";
  else if (name == "no-mrp-switch") s.switch_mrp = false;
  else if (name == "rk4-step") s.dt_s = parameter;
  else throw InputError(name + ": not a variant");
  return s;
}

namespace detail {

void diagnose(Validation& v, const Scenario& scenario, const Scenario& base, const Trajectory& theirs) {
  const double dt_s = v.dt_s;
  // The variants, each RK4 at dt with one slip; fitted parameters by a search on a log scale.
  auto residual = [&](const std::string& name, double p) {
    try {
      return max_of(differences(theirs.sigma_BN, run_at(with_variant(base, name, p), theirs.t).x));
    } catch (const std::exception&) {  // a variant that cannot run (a step that does not divide) explains nothing
      return std::numeric_limits<double>::infinity();
    }
  };
  // Each variant on its own thread (pure runs, each with its own integrator).
  auto score = [&](const std::string& name) {
    Variant var{name, 0.0, "", 0.0};
    if (name.rfind("gmo-", 0) == 0 && name.size() > 3 && name.substr(name.size() - 3) == "-fd") {
      // h from 1e-6 to 100 s by decades, then golden-section on log10 h within a decade of the best
      double best_x = -6.0, best_r = residual(name, 1e-6);
      for (double x = -5.0; x <= 2.0 + 1e-9; x += 1.0) {
        const double r = residual(name, std::pow(10.0, x));
        if (r < best_r) best_r = r, best_x = x;
      }
      double a = best_x - 1.0, b = best_x + 1.0;
      const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
      double c = b - phi * (b - a), d = a + phi * (b - a);
      double rc = residual(name, std::pow(10.0, c)), rd = residual(name, std::pow(10.0, d));
      for (int it = 0; it < 16; ++it) {
        if (rc < rd) b = d, d = c, rd = rc, c = b - phi * (b - a), rc = residual(name, std::pow(10.0, c));
        else a = c, c = d, rc = rd, d = a + phi * (b - a), rd = residual(name, std::pow(10.0, d));
      }
      const double x = rc < rd ? c : d;
      const double r = std::min(rc, rd);
      if (r < best_r) best_r = r, best_x = x;
      var.max_error_rad = best_r;
      var.value = std::pow(10.0, best_x);
      var.parameter = fmt::format("h = {:.3g} s", var.value);
    } else if (name == "rk4-step") {
      // RK4's error goes as dt^4: their error against the truth points at the step; try the
      // divisors of the control period around it.
      const double tc = scenario.control_period_s;
      const double guess = dt_s * std::pow(std::max(v.max_attitude_error_rad, 1e-300) / std::max(v.truncation_error_rad, 1e-300), 0.25);
      const double n_guess = std::clamp(tc / guess, 1.0, 1000.0);
      double best_r = std::numeric_limits<double>::infinity(), best_dt = dt_s;
      for (long n = std::max(1L, static_cast<long>(std::floor(n_guess)) - 1); n <= static_cast<long>(std::ceil(n_guess)) + 1; ++n) {
        const double dt = tc / static_cast<double>(n);
        if (std::abs(dt - dt_s) <= 1e-12 * dt_s) continue;  // that is not a variant
        const double r = residual(name, dt);
        if (r < best_r) best_r = r, best_dt = dt;
      }
      var.max_error_rad = best_r;
      var.value = best_dt;
      var.parameter = fmt::format("dt = {:.6g} s", best_dt);
    } else {
      var.max_error_rad = residual(name, 0.0);
    }
    return var;
  };
  std::vector<std::future<Variant>> jobs;
  for (const std::string& name : variant_names()) jobs.push_back(std::async(std::launch::async, score, name));
  for (auto& j : jobs) v.variants.push_back(j.get());
  std::vector<const Variant*> ranked;
  for (const Variant& x : v.variants) ranked.push_back(&x);
  std::stable_sort(ranked.begin(), ranked.end(), [](const Variant* a, const Variant* b) { return a->max_error_rad < b->max_error_rad; });
  const Variant* best = ranked.front();
  const double runner_up = ranked.size() > 1 ? ranked[1]->max_error_rad : std::numeric_limits<double>::infinity();
  // A variant explains their data when it brings the difference down to RK4's own noise, or to
  // a quarter of what it was and at least twice as far as any other variant does. (Other code
  // reads the finite-difference rate off [w~] differently, which leaves a few per cent: the
  // independent solution in tests/independent leaves 6 %.)
  const bool explains = best->max_error_rad <= v.tolerance_rad ||
                        (best->max_error_rad <= 0.25 * v.rk4_difference_rad && runner_up >= 2.0 * best->max_error_rad);
  if (!v.consistent && explains) {
    v.best_variant = best->name;
    // the per-sample residual of the fit the score came from (the unrounded h or dt)
    const Run r = run_at(with_variant(base, best->name, best->value), theirs.t);
    v.best_residual = differences(theirs.sigma_BN, r.x);
  }
}

}  // namespace detail

}  // namespace marsatt::studies
