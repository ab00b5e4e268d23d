#pragma once
// The SUNDIALS plumbing that the CVODE and ARKODE adapters share (private to the library):
// the context and vectors as RAII, callbacks that latch exceptions instead of unwinding
// through C, flag names, the event-aware stepping loop and the running statistics.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cvodes/cvodes.h>

#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "marsatt/integrator.hpp"
#include "marsatt/integrators/cvode.hpp"
#include "settings.hpp"

namespace marsatt::sundials {


/// The solver's ...GetReturnFlagName: returns a malloc'd string that the caller owns.
using FlagNameFn = char* (*)(long int);


/// A callback's body run without unwinding through C: 0, or -1 after a throw, kept in `latched`
/// for the caller to rethrow (or at once when one is already latched).
template <class F>
int latched_call(std::exception_ptr& latched, F&& f) noexcept {
  if (latched) return -1;
  try {
    f();
    return 0;
  } catch (...) {
    latched = std::current_exception();
    return -1;
  }
}

/// A CVODE(S) solver as CvodeIntegrator configures it: the method, the tolerances and limits, and
/// the nonlinear (and, for BDF, dense linear) solver. The caller frees what it returns;
/// check(flag, where) reports a failed call.
struct CvodeParts {
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
};
CvodeParts make_cvode(const CvodeSettings& s, SUNContext ctx, N_Vector y, N_Vector abstol, CVRhsFn rhs, void* user,
                      const std::function<void(int, const char*)>& check);

/// How the shadow-set switch of sigma_BN is made.
enum class MrpSwitch {
  none,        ///< never (the unswitched set)
  at_root,     ///< a located event |sigma|^2 = 1 (CVODE: its interpolant has the method's order)
  after_step,  ///< after each internal step, as RK4 does (ARKODE: the step end is not interpolated)
};

/// The event-aware stepping loop of an adaptive SUNDIALS solver over [sigma_BN, omega_BN_B]:
/// held inputs and law changes restart the solver, the MRP switch is made as configured,
/// statistics are running totals that survive restarts, and exceptions from the callbacks
/// are latched and rethrown after the solver returns.
class Driver {
 public:
  /// solver: "cvode"; evolve_name: its stepping call ("CVode"); flag_prefix: "CV_".
  Driver(Integrator& owner, std::string solver, std::string evolve_name, std::string flag_prefix,
         FlagNameFn flag_names, MrpSwitch mrp_switch, long long max_total_steps);
  virtual ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  void reset(double t0, const State& x0);   ///< a new problem: totals from zero
  void input_changed();                     ///< the held input changed: restart before the next step
  void law_changed();                       ///< roots re-armed, restart before the next step
  void advance(double t_end);

 protected:
  // Solver hooks.
  /// One solver call towards t_end with the stop time armed (both solvers forget it on
  /// restart): to t_end or a root, or (MrpSwitch::after_step) a single internal step.
  virtual int evolve(double t_end, double* t_ret) = 0;
  /// Restart from y() at t (new_problem: a reset() to a new initial state).
  virtual void restart(double t, bool new_problem) = 0;
  /// Whether a restart within a problem zeroes the solver's own counters (CVodeReInit does,
  /// ARKStepReset does not).
  virtual bool restart_zeroes_counters() const = 0;
  /// The solver's counters (steps, RHS evaluations, error-test failures) since they last restarted.
  virtual IntegratorStats counters() const = 0;
  /// Just the step counter of counters() (checked after every solver call: kept cheap).
  virtual long long step_counter() const = 0;
  virtual void arm_roots(int n, const int* direction) = 0;
  virtual void root_info(int* found) = 0;

  /// Callbacks' bodies; the C trampolines call these and return their value.
  int rhs(double t, N_Vector y, N_Vector ydot);
  int roots(double t, N_Vector y, double* g);
  /// Run f, latching any exception: 0, or -1 after a throw (or when one is already latched).
  template <class F>
  int guarded(F&& f) noexcept {
    return latched_call(latched_, std::forward<F>(f));
  }

  void check(int flag, const char* where, double t = 0.0) const;
  /// Throw the solver's own exception type (CvodeError, ArkodeError).
  [[noreturn]] virtual void fail(const std::string& flag_name, double t, const std::string& where) const = 0;

  Integrator& owner_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  Eigen::Map<State> y() { return Eigen::Map<State>(N_VGetArrayPointer(y_)); }
  void configure_roots();  ///< call once the solver exists, and after a law change

 private:
  void restart_here(bool count);
  void publish();
  void rethrow_latched();

  std::string solver_, evolve_name_, flag_prefix_;
  FlagNameFn flag_names_;
  MrpSwitch mrp_switch_;
  long long max_total_steps_;
  std::exception_ptr latched_;
  IntegratorStats done_;  // totals of the segments whose counters the solver has dropped
  bool needs_restart_ = false;
  bool started_ = false;  // an input held before the first step needs no restart
  int n_roots_ = 0;
};

}  // namespace marsatt::sundials
