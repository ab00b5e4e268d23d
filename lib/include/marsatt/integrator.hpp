#pragma once
// The one small interface every integrator implements, and the one right-hand side they share.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "marsatt/dynamics.hpp"

namespace marsatt {

namespace sundials {
class Driver;
}

/// A control law evaluated inside the right-hand side (continuous control). Between events the
/// torque must be smooth in (t, x); the discrete state (mode, MRP branch) changes only in update().
class ContinuousLaw {
 public:
  virtual ~ContinuousLaw() = default;
  virtual Vec3 torque(double t, const State& x) const = 0;
  /// Number of event functions whose sign changes mark a discontinuity of torque().
  virtual int num_events() const = 0;
  virtual void event_functions(double t, const State& x, double* g) const = 0;
  /// Re-evaluate the discrete state at (t, x). Called at t0, after each located event (CVODE)
  /// or after each full step (RK4).
  virtual void update(double t, const State& x) = 0;
};

/// Running totals; they survive restarts (ReInit) of the underlying solver.
struct IntegratorStats {
  long long steps = 0;
  long long rhs_evals = 0;
  long long error_test_failures = 0;
  long long root_events = 0;   ///< located events of any kind (MRP switches, law events)
  long long mrp_switches = 0;  ///< shadow-set switches of sigma_BN
  long long restarts = 0;      ///< re-initialisations after a discontinuity (not counting reset)
  /// Fixed-step integrators (rk4, erk, splitting): the largest angle the body turns in one step, the
  /// largest |omega| at a step start times dt [rad]. It measures whether dt resolves the motion
  /// (see kRk4StepRotationWarning). cvode and arkode: 0, their steps are error-controlled.
  double max_step_rotation_rad = 0.0;
};

/// Above this rotation per RK4 step the step error of a tumbling body passes ~1e-5 rad over a
/// few hundred seconds (measured with `marsatt compare`: 0.17 rad/step -> 3e-6 rad, 0.52 -> 2e-4,
/// 1.75 -> 4e-2 over 600 s); front ends warn about it.
inline constexpr double kRk4StepRotationWarning = 0.25;

class Integrator {
 public:
  explicit Integrator(const RigidBody& body) : body_(body) {}
  virtual ~Integrator() = default;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  virtual std::string name() const = 0;
  /// Settings as (key, value) text pairs, for reports.
  virtual std::vector<std::pair<std::string, std::string>> settings() const = 0;
  /// A fixed step that must divide the control period of sampled control (erk, splitting; the
  /// setting "<name>.dt_s"); 0 when the integrator has no such constraint.
  virtual double required_step_s() const { return 0.0; }

  /// Start a new problem at (t0, x0); statistics restart from zero.
  virtual void reset(double t0, const State& x0) = 0;
  /// Hold u_B constant from the current time on. A changed value is a discontinuity.
  virtual void hold_input(const Vec3& u_B) = 0;
  /// Evaluate a law inside the right-hand side instead of a held input (nullptr: held input).
  virtual void set_law(ContinuousLaw* law) = 0;
  /// Integrate from time() to t_end (>= time()).
  virtual void advance(double t_end) = 0;

  double time() const { return t_; }
  const State& state() const { return x_; }
  const IntegratorStats& stats() const { return stats_; }
  const RigidBody& body() const { return body_; }
  const ContinuousLaw* law() const { return law_; }

  /// The one right-hand side: rigid body + MRP kinematics driven by the held input or the law.
  State rhs(double t, const State& x) const {
    return body_.derivative(x, law_ != nullptr ? law_->torque(t, x) : u_held_);
  }

 protected:
  RigidBody body_;
  Vec3 u_held_ = Vec3::Zero();
  ContinuousLaw* law_ = nullptr;
  double t_ = 0.0;
  State x_ = State::Zero();
  IntegratorStats stats_;
  friend class sundials::Driver;  // the SUNDIALS adapters' shared stepping loop
};

/// A solver failure: the solver, the call, the flag's name and the time it happened.
class SolverError : public std::runtime_error {
 public:
  SolverError(const std::string& solver, const std::string& flag_name, double t, const std::string& where);
  const std::string& flag_name() const { return flag_; }
  double time() const { return t_; }

 private:
  std::string flag_;
  double t_;
};

}  // namespace marsatt
