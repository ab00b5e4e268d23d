#include "marsatt/cvode.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "marsatt/errors.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/rk4.hpp"

namespace marsatt {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// CVodeGetReturnFlagName returns a malloc'd string that the caller owns (found by LeakSanitizer).
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name != nullptr ? name : "unknown flag";
  std::free(name);
  return s;
}

void check_flag(int flag, const char* where, double t = 0.0) {
  if (flag < 0) throw CvodeError(flag_name(flag), t, where);
}

template <class T>
T* check_ptr(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("cvode: could not create ") + what);
  return p;
}

}  // namespace

CvodeError::CvodeError(const std::string& flag_name, double t, const std::string& where)
    : std::runtime_error("cvode " + where + " failed with " + flag_name + " at t = " + number(t) + " s"),
      flag_(flag_name),
      t_(t) {}

std::string_view method_name(CvodeMethod m) { return m == CvodeMethod::adams ? "adams" : "bdf"; }

std::optional<CvodeMethod> method_from_name(std::string_view name) {
  if (name == "adams") return CvodeMethod::adams;
  if (name == "bdf") return CvodeMethod::bdf;
  return std::nullopt;
}

void CvodeSettings::validate() const {
  auto bad = [](const char* setting, const std::string& what) { throw InvalidSetting(setting, what); };
  if (!(std::isfinite(rtol) && rtol > 0.0 && rtol < 1.0))
    bad("cvode.rtol", "cvode rtol must be in (0, 1), got " + number(rtol));
  // Below ~100 unit roundoffs CVODE cannot meet a relative tolerance and reports
  // CV_TOO_MUCH_ACC or fails its error tests; refuse it up front.
  if (rtol < 1e-14) bad("cvode.rtol", "cvode rtol must be >= 1e-14 (about 100 unit roundoffs), got " + number(rtol));
  if (atol_sigma && !(std::isfinite(*atol_sigma) && *atol_sigma > 0.0))
    bad("cvode.atol_sigma", "cvode atol_sigma must be a finite number > 0");
  if (atol_omega && !(std::isfinite(*atol_omega) && *atol_omega > 0.0))
    bad("cvode.atol_omega", "cvode atol_omega must be a finite number > 0");
  if (max_steps < 1) bad("cvode.max_steps", "cvode max_steps must be >= 1");
  if (max_total_steps < 1) bad("cvode.max_total_steps", "cvode max_total_steps must be >= 1");
  const int order_limit = method == CvodeMethod::adams ? 12 : 5;
  if (max_order < 0 || max_order > order_limit)
    bad("cvode.max_order", "cvode max_order must be in 1.." + std::to_string(order_limit) + " for " +
                               std::string(method_name(method)) + " (0: the maximum)");
  if (!(std::isfinite(max_step_s) && max_step_s >= 0.0))
    bad("cvode.max_step_s", "cvode max_step must be a finite number >= 0");
}

struct CvodeIntegrator::Impl {
  CvodeIntegrator& owner;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  std::exception_ptr latched;
  IntegratorStats done;  // totals of the solver segments before the last ReInit
  bool needs_restart = false;
  bool started = false;  // an input held before the first step needs no restart
  int n_roots = 0;

  explicit Impl(CvodeIntegrator& o) : owner(o) {}
  ~Impl() {
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (nls) SUNNonlinSolFree(nls);
    if (mem) CVodeFree(&mem);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  Eigen::Map<State> y_map() { return Eigen::Map<State>(N_VGetArrayPointer(y)); }

  // Callbacks: never let an exception unwind through C. Latch it, fail, rethrow after CVode.
  static int rhs_cb(realtype t, N_Vector yv, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    if (self->latched) return -1;
    try {
      const Eigen::Map<const State> x(N_VGetArrayPointer(yv));
      Eigen::Map<State> xd(N_VGetArrayPointer(ydot));
      xd = self->owner.rhs(t, x);
      if (!xd.allFinite())
        throw std::runtime_error("non-finite right-hand side (omega_dot or sigma_dot) at t = " + number(t) + " s");
      return 0;
    } catch (...) {
      self->latched = std::current_exception();
      return -1;
    }
  }

  static int root_cb(realtype t, N_Vector yv, realtype* g, void* user) {
    auto* self = static_cast<Impl*>(user);
    if (self->latched) return -1;
    try {
      const Eigen::Map<const State> x(N_VGetArrayPointer(yv));
      int k = 0;
      if (self->owner.settings_.switch_mrp) g[k++] = x.head<3>().squaredNorm() - 1.0;
      if (self->owner.law_ != nullptr) self->owner.law_->event_functions(t, x, g + k);
      return 0;
    } catch (...) {
      self->latched = std::current_exception();
      return -1;
    }
  }

  static int jac_cb(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector,
                    N_Vector) {
    auto* self = static_cast<Impl*>(user);
    try {
      const Mat6 j = self->owner.body_.jacobian(Eigen::Map<const State>(N_VGetArrayPointer(yv)));
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) SM_ELEMENT_D(J, r, c) = j(r, c);
      return 0;
    } catch (...) {
      self->latched = std::current_exception();
      return -1;
    }
  }

  // CVODE's own messages go to stderr by default; failures are reported by exceptions instead.
  static void silent_error_handler(int, const char*, const char*, char*, void*) {}

  void rethrow_latched() {
    if (latched) {
      std::exception_ptr e = latched;
      latched = nullptr;
      needs_restart = true;
      std::rethrow_exception(e);
    }
  }

  // Add the current segment's counters to the totals (CVodeReInit resets them).
  IntegratorStats segment() const {
    long int steps = 0, nfe = 0, netf = 0, nfels = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumErrTestFails(mem, &netf);
    if (owner.settings_.method == CvodeMethod::bdf) CVodeGetNumLinRhsEvals(mem, &nfels);
    IntegratorStats s;
    s.steps = steps;
    s.rhs_evals = nfe + nfels;
    s.error_test_failures = netf;
    return s;
  }
  void publish_stats() {
    const IntegratorStats s = segment();
    IntegratorStats& out = owner.stats_;
    out.steps = done.steps + s.steps;
    out.rhs_evals = done.rhs_evals + s.rhs_evals;
    out.error_test_failures = done.error_test_failures + s.error_test_failures;
    out.root_events = done.root_events;
    out.mrp_switches = done.mrp_switches;
    out.restarts = done.restarts;
  }

  void configure_roots() {
    n_roots = (owner.settings_.switch_mrp ? 1 : 0) + (owner.law_ ? owner.law_->num_events() : 0);
    check_flag(CVodeRootInit(mem, n_roots, n_roots > 0 ? root_cb : nullptr), "CVodeRootInit");
    if (n_roots > 0) {
      std::vector<int> dir(static_cast<std::size_t>(n_roots), 0);
      if (owner.settings_.switch_mrp) dir[0] = 1;  // only |sigma| growing through 1
      check_flag(CVodeSetRootDirection(mem, dir.data()), "CVodeSetRootDirection");
    }
    if (owner.settings_.method == CvodeMethod::bdf)
      check_flag(CVodeSetJacFn(mem, owner.settings_.analytic_jacobian && !owner.law_ ? jac_cb : nullptr),
                 "CVodeSetJacFn");
  }

  // Restart the solver at (t, x): keep the counters, re-arm everything ReInit clears.
  void reinit(double t, const State& x, bool count_restart) {
    const IntegratorStats s = segment();
    done.steps += s.steps;
    done.rhs_evals += s.rhs_evals;
    done.error_test_failures += s.error_test_failures;
    if (count_restart) ++done.restarts;
    y_map() = x;
    check_flag(CVodeReInit(mem, t, y), "CVodeReInit", t);
    needs_restart = false;
  }
};

CvodeIntegrator::CvodeIntegrator(const RigidBody& body, const CvodeSettings& settings)
    : Integrator(body), settings_(settings) {
  settings_.validate();
  impl_ = std::make_unique<Impl>(*this);
  Impl& m = *impl_;
  if (SUNContext_Create(nullptr, &m.ctx) != 0) throw std::runtime_error("cvode: could not create SUNContext");
  m.y = check_ptr(N_VNew_Serial(6, m.ctx), "N_Vector");
  m.abstol = check_ptr(N_VNew_Serial(6, m.ctx), "N_Vector");
  m.y_map() = State::Zero();
  double* a = N_VGetArrayPointer(m.abstol);
  for (int i = 0; i < 3; ++i) a[i] = settings_.atol_sigma_value();
  for (int i = 3; i < 6; ++i) a[i] = settings_.atol_omega_value();

  const bool adams = settings_.method == CvodeMethod::adams;
  m.mem = check_ptr(CVodeCreate(adams ? CV_ADAMS : CV_BDF, m.ctx), "CVODE memory");
  check_flag(CVodeInit(m.mem, Impl::rhs_cb, 0.0, m.y), "CVodeInit");
  check_flag(CVodeSetUserData(m.mem, impl_.get()), "CVodeSetUserData");
  check_flag(CVodeSetErrHandlerFn(m.mem, Impl::silent_error_handler, nullptr), "CVodeSetErrHandlerFn");
  check_flag(CVodeSVtolerances(m.mem, settings_.rtol, m.abstol), "CVodeSVtolerances");
  check_flag(CVodeSetMaxNumSteps(m.mem, settings_.max_steps), "CVodeSetMaxNumSteps");
  if (settings_.max_order > 0) check_flag(CVodeSetMaxOrd(m.mem, settings_.max_order), "CVodeSetMaxOrd");
  if (settings_.max_step_s > 0.0) check_flag(CVodeSetMaxStep(m.mem, settings_.max_step_s), "CVodeSetMaxStep");
  if (adams) {
    m.nls = check_ptr(SUNNonlinSol_FixedPoint(m.y, 0, m.ctx), "fixed-point solver");
    check_flag(CVodeSetNonlinearSolver(m.mem, m.nls), "CVodeSetNonlinearSolver");
  } else {
    m.nls = check_ptr(SUNNonlinSol_Newton(m.y, m.ctx), "Newton solver");
    check_flag(CVodeSetNonlinearSolver(m.mem, m.nls), "CVodeSetNonlinearSolver");
    m.A = check_ptr(SUNDenseMatrix(6, 6, m.ctx), "dense matrix");
    m.ls = check_ptr(SUNLinSol_Dense(m.y, m.A, m.ctx), "dense linear solver");
    check_flag(CVodeSetLinearSolver(m.mem, m.ls, m.A), "CVodeSetLinearSolver");
  }
  m.configure_roots();
}

CvodeIntegrator::~CvodeIntegrator() = default;

std::vector<std::pair<std::string, std::string>> CvodeIntegrator::settings() const {
  return {{"method", std::string(method_name(settings_.method))},
          {"rtol", number(settings_.rtol)},
          {"atol_sigma", number(settings_.atol_sigma_value())},
          {"atol_omega", number(settings_.atol_omega_value())},
          {"max_steps", std::to_string(settings_.max_steps)},
          {"max_total_steps", std::to_string(settings_.max_total_steps)},
          {"max_order", std::to_string(settings_.max_order)},
          {"max_step_s", number(settings_.max_step_s)},
          {"analytic_jacobian", settings_.analytic_jacobian ? "true" : "false"},
          {"switch_mrp", settings_.switch_mrp ? "true" : "false"}};
}

void CvodeIntegrator::reset(double t0, const State& x0) {
  Impl& m = *impl_;
  m.latched = nullptr;
  t_ = t0;
  x_ = x0;
  m.y_map() = x0;
  check_flag(CVodeReInit(m.mem, t0, m.y), "CVodeReInit", t0);
  m.done = {};
  m.needs_restart = false;
  m.started = false;
  stats_ = {};
}

void CvodeIntegrator::hold_input(const Vec3& u_B) {
  if (u_B != u_held_) {
    u_held_ = u_B;
    if (impl_->started) impl_->needs_restart = true;
  }
}

void CvodeIntegrator::set_law(ContinuousLaw* law) {
  if (law == law_) return;
  law_ = law;
  impl_->configure_roots();
  impl_->needs_restart = true;
}

void CvodeIntegrator::advance(double t_end) {
  Impl& m = *impl_;
  if (!(t_end >= t_)) throw std::invalid_argument("cvode: cannot advance backwards in time");
  if (t_end == t_) return;
  if (m.needs_restart) m.reinit(t_, x_, true);
  m.started = true;
  // CVODE cannot start on an interval within rounding of t (CV_TOO_CLOSE); one RK4 step is exact
  // to rounding there.
  if (t_end - t_ <= 1e-10 * std::max(1.0, std::abs(t_))) {
    x_ = rk4_step([this](double t, const State& x) { return rhs(t, x); }, t_, x_, t_end - t_);
    t_ = t_end;
    m.reinit(t_, x_, false);
    m.done.rhs_evals += 4;
    m.publish_stats();
    return;
  }
  while (t_ < t_end) {
    // A stop time is not cleared by reaching it, and ReInit forgets it: arm it on every call.
    check_flag(CVodeSetStopTime(m.mem, t_end), "CVodeSetStopTime", t_);
    realtype t_ret = t_;
    const int flag = CVode(m.mem, t_end, m.y, &t_ret, CV_NORMAL);
    m.rethrow_latched();
    if (flag < 0) {
      m.needs_restart = true;
      throw CvodeError(flag_name(flag), t_ret, "CVode");
    }
    x_ = m.y_map();
    m.publish_stats();
    if (stats_.steps > settings_.max_total_steps) {
      m.needs_restart = true;
      throw CvodeError("CV_TOO_MUCH_WORK", t_ret,
                       "run (more than max_total_steps = " + std::to_string(settings_.max_total_steps) + " steps)");
    }
    if (flag == CV_ROOT_RETURN) {
      t_ = t_ret;
      std::vector<int> found(static_cast<std::size_t>(m.n_roots), 0);
      check_flag(CVodeGetRootInfo(m.mem, found.data()), "CVodeGetRootInfo", t_);
      ++m.done.root_events;
      if (settings_.switch_mrp && found[0] != 0) {
        x_.head<3>() = mrp_shadow(x_.head<3>());
        ++m.done.mrp_switches;
      }
      if (law_ != nullptr) law_->update(t_, x_);
      m.reinit(t_, x_, true);
    } else {
      t_ = t_end;  // CV_TSTOP_RETURN lands on t_end exactly
    }
  }
  m.publish_stats();
}

}  // namespace marsatt
