#include "marsatt/integrators/rk4.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "fixed_step_impl.hpp"
#include "marsatt/errors.hpp"

namespace marsatt {

namespace {

// The RK4 step with the MRP switch applied to each stage state (the slip switch_in_stages): the
// stages' slopes then belong to the other set, and their combination is no longer RK4.
template <class F>
State rk4_step_switching_stages(const F& f, double t, const State& x, double h) {
  const auto shorter = [](State s) {
    if (s.head<3>().squaredNorm() > 1.0) s.head<3>() = mrp_shadow(s.head<3>());
    return s;
  };
  const State k1 = f(t, x);
  const State k2 = f(t + 0.5 * h, shorter(x + 0.5 * h * k1));
  const State k3 = f(t + 0.5 * h, shorter(x + 0.5 * h * k2));
  const State k4 = f(t + h, shorter(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace

void Rk4Settings::validate() const {
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    throw InvalidSetting("rk4.dt_s", "rk4 step dt must be a finite number > 0, got " + std::to_string(dt_s));
}

StepPlan StepPlan::of(double span, double dt) {
  StepPlan p;
  if (!(span > 0.0)) return p;
  const double n = std::round(span / dt);
  if (n >= 1.0 && std::abs(n * dt - span) <= 1e-9 * dt) {  // a whole number of steps, to rounding
    p.full = static_cast<long long>(n);
    return p;
  }
  p.full = static_cast<long long>(std::floor(span / dt));
  while (p.full > 0 && static_cast<double>(p.full) * dt > span) --p.full;
  p.last_h = span - static_cast<double>(p.full) * dt;
  return p;
}

void FixedStepIntegrator::reset(double t0, const State& x0) {
  t_ = t0;
  x_ = x0;
  stats_ = {};
  max_rate_squared_ = 0.0;
}

Rk4Integrator::Rk4Integrator(const RigidBody& body, const Rk4Settings& settings)
    : FixedStepIntegrator(body, settings.dt_s, settings.switch_mrp), settings_(settings) {
  settings_.validate();
}

std::vector<std::pair<std::string, std::string>> Rk4Integrator::settings() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", settings_.dt_s);
  std::vector<std::pair<std::string, std::string>> s = {{"dt_s", buf}, {"switch_mrp", settings_.switch_mrp ? "true" : "false"}};
  if (settings_.switch_in_stages) s.emplace_back("switch_in_stages", "true");
  return s;
}

void Rk4Integrator::advance(double t_end) {
  if (settings_.switch_in_stages)
    steps_to(t_end, 4, [](const auto& f, double t, const State& x, double h) { return rk4_step_switching_stages(f, t, x, h); });
  else
    steps_to(t_end, 4, [](const auto& f, double t, const State& x, double h) { return rk4_step(f, t, x, h); });
}

}  // namespace marsatt
