#include "marsatt/integrators/cvode.hpp"

#include <cvodes/cvodes.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <string>

#include "marsatt/errors.hpp"
#include "sundials.hpp"

namespace marsatt {

using sundials::number;

namespace {

template <class T>
T* check_ptr(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("cvode: could not create ") + what);
  return p;
}

}  // namespace

namespace {
// CVODE's own messages go to stderr by default; failures are reported by exceptions instead.
void silent_handler(int, const char*, const char*, char*, void*) {}
}  // namespace

sundials::CvodeParts sundials::make_cvode(const CvodeSettings& s, SUNContext ctx, N_Vector y, N_Vector abstol, CVRhsFn rhs,
                                          void* user, const std::function<void(int, const char*)>& check) {
  CvodeParts p;
  const bool adams = s.method == CvodeMethod::adams;
  p.mem = check_ptr(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx), "CVODE memory");
  check(CVodeInit(p.mem, rhs, 0.0, y), "CVodeInit");
  check(CVodeSetUserData(p.mem, user), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(p.mem, silent_handler, nullptr), "CVodeSetErrHandlerFn");
  check(CVodeSVtolerances(p.mem, s.rtol, abstol), "CVodeSVtolerances");
  check(CVodeSetMaxNumSteps(p.mem, s.max_steps), "CVodeSetMaxNumSteps");
  if (s.max_order > 0) check(CVodeSetMaxOrd(p.mem, s.max_order), "CVodeSetMaxOrd");
  if (s.max_step_s > 0.0) check(CVodeSetMaxStep(p.mem, s.max_step_s), "CVodeSetMaxStep");
  if (adams) {
    p.nls = check_ptr(SUNNonlinSol_FixedPoint(y, 0, ctx), "fixed-point solver");
    check(CVodeSetNonlinearSolver(p.mem, p.nls), "CVodeSetNonlinearSolver");
  } else {
    p.nls = check_ptr(SUNNonlinSol_Newton(y, ctx), "Newton solver");
    check(CVodeSetNonlinearSolver(p.mem, p.nls), "CVodeSetNonlinearSolver");
    p.A = check_ptr(SUNDenseMatrix(6, 6, ctx), "dense matrix");
    p.ls = check_ptr(SUNLinSol_Dense(y, p.A, ctx), "dense linear solver");
    check(CVodeSetLinearSolver(p.mem, p.ls, p.A), "CVodeSetLinearSolver");
  }
  return p;
}

namespace {

struct CvodeDriver final : sundials::Driver {
  const CvodeSettings& settings;
  N_Vector abstol = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;

  CvodeDriver(Integrator& o, const CvodeSettings& s)
      : Driver(o, "cvode", "CVode", "CV_", CVodeGetReturnFlagName,
               s.switch_mrp ? sundials::MrpSwitch::at_root : sundials::MrpSwitch::none, s.max_total_steps), settings(s) {
    abstol = check_ptr(N_VNew_Serial(6, ctx_), "N_Vector");
    double* a = N_VGetArrayPointer(abstol);
    for (int i = 0; i < 3; ++i) a[i] = s.atol_sigma_value();
    for (int i = 3; i < 6; ++i) a[i] = s.atol_omega_value();

    const sundials::CvodeParts parts =
        sundials::make_cvode(s, ctx_, y_, abstol, rhs_cb, this, [this](int flag, const char* where) { check(flag, where); });
    mem = parts.mem;
    nls = parts.nls;
    A = parts.A;
    ls = parts.ls;
    configure_roots();
  }
  ~CvodeDriver() override {
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (nls) SUNNonlinSolFree(nls);
    if (mem) CVodeFree(&mem);
    if (abstol) N_VDestroy(abstol);
  }

  [[noreturn]] void fail(const std::string& flag_name, double t, const std::string& where) const override {
    throw CvodeError(flag_name, t, where);
  }

  int evolve(double t_end, double* t_ret) override {
    // A stop time is not cleared by reaching it, and ReInit forgets it: arm it on every call.
    check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime", *t_ret);
    return CVode(mem, t_end, y_, t_ret, CV_NORMAL);
  }
  void restart(double t, bool) override { check(CVodeReInit(mem, t, y_), "CVodeReInit", t); }
  bool restart_zeroes_counters() const override { return true; }
  IntegratorStats counters() const override {
    long int steps = 0, nfe = 0, netf = 0, nfels = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumErrTestFails(mem, &netf);
    if (settings.method == CvodeMethod::bdf) CVodeGetNumLinRhsEvals(mem, &nfels);
    IntegratorStats s;
    s.steps = steps;
    s.rhs_evals = nfe + nfels;
    s.error_test_failures = netf;
    return s;
  }
  long long step_counter() const override {
    long int steps = 0;
    CVodeGetNumSteps(mem, &steps);
    return steps;
  }
  void arm_roots(int n, const int* direction) override {
    check(CVodeRootInit(mem, n, n > 0 ? roots_cb : nullptr), "CVodeRootInit");
    if (n > 0) check(CVodeSetRootDirection(mem, const_cast<int*>(direction)), "CVodeSetRootDirection");
    if (settings.method == CvodeMethod::bdf)
      check(CVodeSetJacFn(mem, settings.analytic_jacobian && !owner_.law() ? jac_cb : nullptr), "CVodeSetJacFn");
  }
  void root_info(int* found) override { check(CVodeGetRootInfo(mem, found), "CVodeGetRootInfo"); }

  // C trampolines.
  static int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* self) { return static_cast<CvodeDriver*>(self)->rhs(t, y, ydot); }
  static int roots_cb(realtype t, N_Vector y, realtype* g, void* self) { return static_cast<CvodeDriver*>(self)->roots(t, y, g); }
  static int jac_cb(realtype, N_Vector yv, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<CvodeDriver*>(user);
    return self->guarded([&] {
      const Mat6 j = self->owner_.body().jacobian(Eigen::Map<const State>(N_VGetArrayPointer(yv)));
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) SM_ELEMENT_D(J, r, c) = j(r, c);
    });
  }
};

}  // namespace

CvodeIntegrator::CvodeIntegrator(const RigidBody& body, const CvodeSettings& settings)
    : SundialsIntegrator(body), settings_(settings) {
  settings_.validate();
  driver_ = std::make_unique<CvodeDriver>(*this, settings_);
}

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

}  // namespace marsatt
