#pragma once
// The definition of FixedStepIntegrator's stepping loop (private: included by rk4.cpp, erk.cpp).
#include <cmath>
#include <stdexcept>

#include "marsatt/integrators/fixed_step.hpp"
#include "marsatt/kinematics.hpp"

namespace marsatt {

template <class Step>
void FixedStepIntegrator::steps_to(double t_end, long long evals_per_step, const Step& step) {
  if (t_end < t_) throw std::invalid_argument(name() + ": cannot advance backwards in time");
  if (law_ == nullptr) {
    const Vec3 u = u_held_;
    loop(t_end, evals_per_step, [this, &u](double, const State& x) { return body_.derivative(x, u); }, step);
  } else {
    loop(t_end, evals_per_step, [this](double t, const State& x) { return rhs(t, x); }, step);
  }
}

template <class F, class Step>
void FixedStepIntegrator::loop(double t_end, long long evals_per_step, const F& f, const Step& step) {
  const double dt = dt_;
  const double t0 = t_;
  const StepPlan plan = StepPlan::of(t_end - t0, dt);
  for (long long k = 0; k < plan.steps(); ++k) {
    const double h = plan.h(k, dt);
    max_rate_squared_ = std::max(max_rate_squared_, x_.tail<3>().squaredNorm());
    x_ = step(f, t_, x_, h);
    t_ = plan.end_of(k, t0, dt, t_end);
    ++stats_.steps;
    stats_.rhs_evals += evals_per_step;
    if (switch_mrp_ && eq::beyond_short_set<double>(x_.head<3>())) {  // the switch, as in equations.hpp
      x_.head<3>() = eq::mrp_shadow<double>(x_.head<3>());
      ++stats_.mrp_switches;
    }
    if (law_ != nullptr) law_->update(t_, x_);
  }
  t_ = std::max(t_, t_end);
  stats_.max_step_rotation_rad = std::sqrt(max_rate_squared_) * dt;
}

}  // namespace marsatt
