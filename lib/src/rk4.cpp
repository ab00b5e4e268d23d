#include "marsatt/rk4.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "marsatt/errors.hpp"
#include "marsatt/kinematics.hpp"

namespace marsatt {

void Rk4Settings::validate() const {
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    throw InvalidSetting("rk4.dt_s", "rk4 step dt must be a finite number > 0, got " + std::to_string(dt_s));
}

Rk4Integrator::Rk4Integrator(const RigidBody& body, const Rk4Settings& settings)
    : Integrator(body), settings_(settings) {
  settings_.validate();
}

std::vector<std::pair<std::string, std::string>> Rk4Integrator::settings() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", settings_.dt_s);
  return {{"dt_s", buf}, {"switch_mrp", settings_.switch_mrp ? "true" : "false"}};
}

void Rk4Integrator::reset(double t0, const State& x0) {
  t_ = t0;
  x_ = x0;
  stats_ = {};
  max_rate_squared_ = 0.0;
}

void Rk4Integrator::advance(double t_end) {
  if (t_end < t_) throw std::invalid_argument("rk4: cannot advance backwards in time");
  // The held input is the common case: its right-hand side skips the law test at every stage
  // and inlines (the same arithmetic as rhs(), so the same bits).
  if (law_ == nullptr) {
    const Vec3 u = u_held_;
    steps_to(t_end, [this, &u](double, const State& x) { return body_.derivative(x, u); });
  } else {
    steps_to(t_end, [this](double t, const State& x) { return rhs(t, x); });
  }
}

template <class F>
void Rk4Integrator::steps_to(double t_end, const F& f) {
  const double dt = settings_.dt_s;
  while (t_ < t_end) {
    // Clip the last step to the final time; a remainder within rounding of dt is a full step.
    const double remaining = t_end - t_;
    const bool last = remaining <= dt * (1.0 + 1e-12);
    const double h = last ? remaining : dt;
    max_rate_squared_ = std::max(max_rate_squared_, x_.tail<3>().squaredNorm());
    x_ = rk4_step(f, t_, x_, h);
    t_ = last ? t_end : t_ + h;
    ++stats_.steps;
    stats_.rhs_evals += 4;
    if (settings_.switch_mrp && x_.head<3>().squaredNorm() > 1.0) {
      x_.head<3>() = mrp_shadow(x_.head<3>());
      ++stats_.mrp_switches;
    }
    if (law_ != nullptr) law_->update(t_, x_);
  }
  stats_.max_step_rotation_rad = std::sqrt(max_rate_squared_) * dt;
}

}  // namespace marsatt
