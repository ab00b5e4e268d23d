#include "sundials.hpp"

#include "marsatt/integrators/sundials_integrator.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "marsatt/errors.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/kinematics.hpp"

namespace marsatt {

SolverError::SolverError(const std::string& solver, const std::string& flag_name, double t, const std::string& where)
    : std::runtime_error(solver + " " + where + " failed with " + flag_name + " at t = " + sundials::number(t) + " s"),
      flag_(flag_name),
      t_(t) {}

namespace sundials {

Driver::Driver(Integrator& owner, std::string solver, std::string evolve_name, std::string flag_prefix,
               FlagNameFn flag_names, MrpSwitch mrp_switch, long long max_total_steps)
    : owner_(owner),
      solver_(std::move(solver)),
      evolve_name_(std::move(evolve_name)),
      flag_prefix_(std::move(flag_prefix)),
      flag_names_(flag_names),
      mrp_switch_(mrp_switch),
      max_total_steps_(max_total_steps) {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error(solver_ + ": could not create SUNContext");
  y_ = N_VNew_Serial(6, ctx_);
  if (y_ == nullptr) {
    SUNContext_Free(&ctx_);
    throw std::runtime_error(solver_ + ": could not create N_Vector");
  }
  y() = State::Zero();
}

Driver::~Driver() {
  N_VDestroy(y_);
  SUNContext_Free(&ctx_);
}

void Driver::check(int flag, const char* where, double t) const {
  if (flag >= 0) return;
  char* name = flag_names_(flag);
  const std::string s = name != nullptr ? name : "unknown flag";
  std::free(name);
  fail(s, t, where);
}

int Driver::rhs(double t, N_Vector yv, N_Vector ydot) {
  return guarded([&] {
    const Eigen::Map<const State> x(N_VGetArrayPointer(yv));
    Eigen::Map<State> xd(N_VGetArrayPointer(ydot));
    xd = owner_.rhs(t, x);
    if (!xd.allFinite())
      throw std::runtime_error("non-finite right-hand side (omega_dot or sigma_dot) at t = " + number(t) + " s");
  });
}

int Driver::roots(double t, N_Vector yv, double* g) {
  return guarded([&] {
    const Eigen::Map<const State> x(N_VGetArrayPointer(yv));
    int k = 0;
    if (mrp_switch_ == MrpSwitch::at_root) g[k++] = x.head<3>().squaredNorm() - 1.0;
    if (owner_.law_ != nullptr) owner_.law_->event_functions(t, x, g + k);
  });
}

void Driver::configure_roots() {
  const bool mrp_root = mrp_switch_ == MrpSwitch::at_root;
  n_roots_ = (mrp_root ? 1 : 0) + (owner_.law_ ? owner_.law_->num_events() : 0);
  std::vector<int> dir(static_cast<std::size_t>(n_roots_), 0);
  if (mrp_root) dir[0] = 1;  // only |sigma| growing through 1
  arm_roots(n_roots_, dir.data());
}

void Driver::rethrow_latched() {
  if (latched_) {
    std::exception_ptr e = latched_;
    latched_ = nullptr;
    needs_restart_ = true;
    std::rethrow_exception(e);
  }
}

void Driver::publish() {
  const IntegratorStats s = counters();
  IntegratorStats& out = owner_.stats_;
  out.steps = done_.steps + s.steps;
  out.rhs_evals = done_.rhs_evals + s.rhs_evals;
  out.error_test_failures = done_.error_test_failures + s.error_test_failures;
  out.root_events = done_.root_events;
  out.mrp_switches = done_.mrp_switches;
  out.restarts = done_.restarts;
}

// Restart at the owner's (t, x), keeping the totals.
void Driver::restart_here(bool count) {
  if (restart_zeroes_counters()) {
    const IntegratorStats s = counters();
    done_.steps += s.steps;
    done_.rhs_evals += s.rhs_evals;
    done_.error_test_failures += s.error_test_failures;
  }
  y() = owner_.x_;
  restart(owner_.t_, false);
  if (count) ++done_.restarts;
  needs_restart_ = false;
}

void Driver::reset(double t0, const State& x0) {
  latched_ = nullptr;
  owner_.t_ = t0;
  owner_.x_ = x0;
  y() = x0;
  restart(t0, true);
  done_ = {};
  needs_restart_ = false;
  started_ = false;
  owner_.stats_ = {};
}

void Driver::input_changed() {
  if (started_) needs_restart_ = true;
}

void Driver::law_changed() {
  configure_roots();
  needs_restart_ = true;
}

void Driver::advance(double t_end) {
  double& t = owner_.t_;
  State& x = owner_.x_;
  if (!(t_end >= t)) throw std::invalid_argument(solver_ + ": cannot advance backwards in time");
  if (t_end == t) return;
  if (needs_restart_) restart_here(true);
  started_ = true;
  // The solvers cannot start on an interval within rounding of t (TOO_CLOSE); one RK4 step is
  // exact to rounding there.
  if (t_end - t <= 1e-10 * std::max(1.0, std::abs(t))) {
    x = rk4_step([this](double tt, const State& xx) { return owner_.rhs(tt, xx); }, t, x, t_end - t);
    t = t_end;
    restart_here(false);
    done_.rhs_evals += 4;
    publish();
    return;
  }
  while (t < t_end) {
    double t_ret = t;
    const int flag = evolve(t_end, &t_ret);
    if (latched_ || flag < 0) publish();
    rethrow_latched();
    if (flag < 0) {
      needs_restart_ = true;
      check(flag, evolve_name_.c_str(), t_ret);
    }
    x = y();
    if (done_.steps + step_counter() > max_total_steps_) {
      needs_restart_ = true;
      publish();
      fail(flag_prefix_ + "TOO_MUCH_WORK", t_ret, "run (more than max_total_steps = " + std::to_string(max_total_steps_) + " steps)");
    }
    if (flag == 2) {  // CV_ROOT_RETURN == ARK_ROOT_RETURN
      t = t_ret;
      std::vector<int> found(static_cast<std::size_t>(n_roots_), 0);
      root_info(found.data());
      ++done_.root_events;
      if (mrp_switch_ == MrpSwitch::at_root && found[0] != 0) {
        x.head<3>() = mrp_shadow(x.head<3>());
        ++done_.mrp_switches;
      }
      if (owner_.law_ != nullptr) owner_.law_->update(t, x);
      restart_here(true);
      continue;
    }
    // A stop-time return (flag 1 in both solvers) lands on t_end exactly.
    t = flag == 1 || t_ret >= t_end ? t_end : t_ret;
    if (mrp_switch_ == MrpSwitch::after_step && x.head<3>().squaredNorm() > 1.0) {
      x.head<3>() = mrp_shadow(x.head<3>());
      ++done_.mrp_switches;
      restart_here(false);  // a one-step method restarts for free: not counted as a restart
    }
    // The root fires only as |sigma| grows through 1; a start on |sigma| = 1 itself (a zero at
    // the initial point, which the solver sets aside) whose |sigma| then grows at second order
    // (sigma . omega = 0) is never seen. Switched here, at the return, the same attitude.
    if (mrp_switch_ == MrpSwitch::at_root && x.head<3>().squaredNorm() > 1.0) {
      x.head<3>() = mrp_shadow(x.head<3>());
      ++done_.mrp_switches;
      restart_here(true);
    }
  }
  publish();
}

}  // namespace sundials

SundialsIntegrator::SundialsIntegrator(const RigidBody& body) : Integrator(body) {}
SundialsIntegrator::~SundialsIntegrator() = default;

void SundialsIntegrator::reset(double t0, const State& x0) { driver_->reset(t0, x0); }

void SundialsIntegrator::hold_input(const Vec3& u_B) {
  if (u_B != u_held_) {
    u_held_ = u_B;
    driver_->input_changed();
  }
}

void SundialsIntegrator::set_law(ContinuousLaw* law) {
  if (law == law_) return;
  law_ = law;
  driver_->law_changed();
}

void SundialsIntegrator::advance(double t_end) { driver_->advance(t_end); }

}  // namespace marsatt
