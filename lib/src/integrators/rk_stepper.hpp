#pragma once
// rk4 and erk as a stepper for any number type T (private to lib/src): double, Dual (the
// sensitivities, src/sensitivity/loop.hpp) and SIMD lanes (the batch engine, src/batch). The
// body in T, and the fixed-step loop's conventions (fixed_step_impl.hpp): the input held over each
// step, the last step clipped, the MRP switch after each full step.
#include <algorithm>

#include "erk_step.hpp"
#include "marsatt/equations.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/integrators/rk4.hpp"

namespace marsatt {

template <class T>
struct Body {
  eq::Mat3T<T> inertia, inertia_inv;
  bool diagonal = false;
};

// rk4 and erk with the fixed-step loop's conventions (fixed_step_impl.hpp): the input held over
// each step, the last step clipped, the MRP switch after each full step.
// Erk picks the scheme at compile time: rk4's dual run holds no Butcher table.
template <class T, bool Erk>
class RkStepper {
 public:
  RkStepper(const IntegratorConfig& ic, const Body<T>& body) : body_(body) {
    if constexpr (!Erk) {
      dt_ = ic.rk4.dt_s;
      switch_mrp_ = ic.rk4.switch_mrp;
    } else {
      dt_ = ic.erk.dt_s;
      switch_mrp_ = ic.erk.switch_mrp;
      table_ = load_butcher_table(ic.erk.method);
    }
  }
  static constexpr bool takes_law = true;
  void reset(const eq::StateT<T>& x0) {
    x_ = x0;
    t_ = 0.0;
  }
  const eq::StateT<T>& state() const { return x_; }

  /// Sampled control: u held from t0 to t_end.
  void advance(const eq::Vec3T<T>& u, double t0, double t_end) {
    const auto f = [this, &u](double, const eq::StateT<T>& y) {
      return eq::rigid_body_rate<T>(body_.inertia, body_.inertia_inv, body_.diagonal, y, u);
    };
    steps(f, t0, t_end, [](double, const eq::StateT<T>&) {});
  }
  /// Continuous control (FixedStepIntegrator with a law): u = law.torque(t, x) at every stage,
  /// the law updated after each step, from the stepper's time to t_end.
  template <class Law>
  void advance_law(Law& law, double t_end) {
    const auto f = [this, &law](double t, const eq::StateT<T>& y) {
      return eq::rigid_body_rate<T>(body_.inertia, body_.inertia_inv, body_.diagonal, y, law.torque(t, y));
    };
    steps(f, t_, t_end, [&law](double t, const eq::StateT<T>& x) { law.update(t, x); });
    t_ = std::max(t_, t_end);
  }
  double time() const { return t_; }
  /// The right-hand side evaluations of a step, as the scalar integrator counts them.
  long long evals_per_step() const { return Erk ? table_.needed_stages : 4; }

 private:
  template <class F, class After>
  void steps(const F& f, double t0, double t_end, const After& after_step) {
    const StepPlan plan = StepPlan::of(t_end - t0, dt_);
    double t = t0;
    for (long long k = 0; k < plan.steps(); ++k) {
      const double h = plan.h(k, dt_);
      if constexpr (!Erk) {
        x_ = rk4_step(f, t, x_, h);
      } else {
        if (h != scaled_h_) {
          scaled_ = scaled_by(table_, h);
          scaled_h_ = h;
        }
        switch (table_.stages) {
          case 7: x_ = erk_step<7>(scaled_, f, t, x_); break;
          case 8: x_ = erk_step<8>(scaled_, f, t, x_); break;
          case 13: x_ = erk_step<13>(scaled_, f, t, x_); break;
          default: no_erk_kernel(table_.stages);
        }
      }
      t = plan.end_of(k, t0, dt_, t_end);
      // the switch after each full step, by choose(): a branch for double and Dual, a select for lanes
      if (switch_mrp_) x_.template head<3>() = eq::mrp_short<T>(x_.template head<3>());
      after_step(t, x_);
    }
    t_ = t;
  }

 private:
  const Body<T>& body_;
  double dt_ = 1.0;
  bool switch_mrp_ = true;
  ButcherTable table_, scaled_;
  double scaled_h_ = 0.0;
  eq::StateT<T> x_;
  double t_ = 0.0;
};

}  // namespace marsatt
