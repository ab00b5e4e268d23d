#pragma once
// The course's fixed-step RK4 reference integrator.
#include "marsatt/integrators/fixed_step.hpp"

namespace marsatt {

/// One classical RK4 step of x_dot = f(t, x), for a state X of any number type.
template <class F, class X>
X rk4_step(const F& f, double t, const X& x, double h) {
  const X k1 = f(t, x);
  const X k2 = f(t + 0.5 * h, X(x + 0.5 * h * k1));
  const X k3 = f(t + 0.5 * h, X(x + 0.5 * h * k2));
  const X k4 = f(t + h, X(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

struct Rk4Settings {
  double dt_s = 1.0;       ///< step [s], > 0; must divide the control period
  bool switch_mrp = true;  ///< switch sigma to its shadow set after a full step when |sigma| > 1
  /// A slip: the switch also applied to each stage's state before its derivative (the stages'
  /// slopes then belong to the other set, and their combination is no longer RK4).
  bool switch_in_stages = false;
  void validate() const;   ///< throws std::invalid_argument naming the bad setting
};

/// Fixed-step RK4 with the course's conventions: the input is held over each step, the MRP
/// switch happens after the full step and never inside the stages, and the last step is
/// clipped to the final time.
class Rk4Integrator final : public FixedStepIntegrator {
 public:
  Rk4Integrator(const RigidBody& body, const Rk4Settings& settings);

  std::string name() const override { return "rk4"; }
  std::vector<std::pair<std::string, std::string>> settings() const override;
  /// dt must divide the control period of sampled control: a step across a control instant
  /// would be clipped there, and the run would silently be RK4 at another step.
  double required_step_s() const override { return settings_.dt_s; }
  void advance(double t_end) override;

 private:
  Rk4Settings settings_;
};

}  // namespace marsatt
