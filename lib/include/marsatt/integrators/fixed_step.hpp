#pragma once
// The shared loop of the fixed-step integrators (rk4, erk): the course's conventions.
#include "marsatt/integrator.hpp"

namespace marsatt {

/// A fixed step dt with the input held over each step, the MRP switch after each full step
/// (never inside the stages), the law updated after each step, the last step clipped to the
/// final time, and the largest rotation per step recorded.
/// How a span is cut into fixed steps: `full` steps of dt, then one clipped step of `last_h`
/// when the span is not a whole number of steps (within 1e-9 dt). Stepping by index, t0 + k dt,
/// adds no sliver steps from an accumulated time. Shared with the splitting integrator.
struct StepPlan {
  long long full = 0;
  double last_h = 0.0;  ///< 0: no clipped step
  static StepPlan of(double span, double dt);
  long long steps() const { return full + (last_h > 0.0 ? 1 : 0); }
  /// The length of step k and the time it ends at, from t0: the last lands on t_end exactly.
  double h(long long k, double dt) const { return k == full ? last_h : dt; }
  double end_of(long long k, double t0, double dt, double t_end) const {
    return k + 1 == steps() ? t_end : t0 + static_cast<double>(k + 1) * dt;
  }
};

class FixedStepIntegrator : public Integrator {
 public:
  FixedStepIntegrator(const RigidBody& body, double dt_s, bool switch_mrp)
      : Integrator(body), dt_(dt_s), switch_mrp_(switch_mrp) {}

  void reset(double t0, const State& x0) override;
  void hold_input(const Vec3& u_B) override { u_held_ = u_B; }
  void set_law(ContinuousLaw* law) override { law_ = law; }

 protected:
  /// Steps to t_end with step(f, t, x, h) -> x(t + h), evals_per_step RHS evaluations each.
  /// With a held input, f is an inlined right-hand side that skips the law test (the same
  /// arithmetic as rhs(), so the same bits). Defined in fixed_step_impl.hpp.
  template <class Step>
  void steps_to(double t_end, long long evals_per_step, const Step& step);

  double dt_;
  bool switch_mrp_;

 private:
  template <class F, class Step>
  void loop(double t_end, long long evals_per_step, const F& f, const Step& step);
  double max_rate_squared_ = 0.0;  // max |omega|^2 at the step starts since reset
};

}  // namespace marsatt
