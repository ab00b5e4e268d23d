#include "marsatt/integrators/arkode.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>

#include <cmath>
#include <string>

#include "butcher_ids.hpp"
#include "marsatt/errors.hpp"
#include "sundials.hpp"

namespace marsatt {

using sundials::number;

namespace {

struct ArkodeDriver final : sundials::Driver {
  const ArkodeSettings& settings;
  N_Vector abstol = nullptr;
  void* mem = nullptr;

  ArkodeDriver(Integrator& o, const ArkodeSettings& s)
      : Driver(o, "arkode", "ARKStepEvolve", "ARK_", ARKStepGetReturnFlagName,
               s.switch_mrp ? sundials::MrpSwitch::after_step : sundials::MrpSwitch::none, s.max_total_steps),
        settings(s) {
    abstol = N_VNew_Serial(6, ctx_);
    if (abstol == nullptr) throw std::runtime_error("arkode: could not create N_Vector");
    double* a = N_VGetArrayPointer(abstol);
    for (int i = 0; i < 3; ++i) a[i] = s.atol_sigma_value();
    for (int i = 3; i < 6; ++i) a[i] = s.atol_omega_value();
    mem = ARKStepCreate(rhs_cb, nullptr, 0.0, y_, ctx_);  // explicit only
    if (mem == nullptr) throw std::runtime_error("arkode: could not create ARKStep memory");
    check(ARKStepSetTableNum(mem, ARKODE_DIRK_NONE, arkode_table_id(s.method)), "ARKStepSetTableNum");
    check(ARKStepSetUserData(mem, this), "ARKStepSetUserData");
    check(ARKStepSetErrHandlerFn(mem, silent_error_handler, nullptr), "ARKStepSetErrHandlerFn");
    check(ARKStepSVtolerances(mem, s.rtol, abstol), "ARKStepSVtolerances");
    check(ARKStepSetMaxNumSteps(mem, s.max_steps), "ARKStepSetMaxNumSteps");
    if (s.max_step_s > 0.0) check(ARKStepSetMaxStep(mem, s.max_step_s), "ARKStepSetMaxStep");
    if (s.fixed_step_s > 0.0) check(ARKStepSetFixedStep(mem, s.fixed_step_s), "ARKStepSetFixedStep");
    check(ARKStepSetInterpolantDegree(mem, 5), "ARKStepSetInterpolantDegree");  // for located events
    configure_roots();
  }
  ~ArkodeDriver() override {
    if (mem) ARKStepFree(&mem);
    if (abstol) N_VDestroy(abstol);
  }

  [[noreturn]] void fail(const std::string& flag_name, double t, const std::string& where) const override {
    throw ArkodeError(flag_name, t, where);
  }

  int evolve(double t_end, double* t_ret) override {
    // Reset and ReInit both clear the stop time: arm it on every call.
    check(ARKStepSetStopTime(mem, t_end), "ARKStepSetStopTime", *t_ret);
    // One internal step per call: the MRP switch is made at the step's end, which ARKODE
    // returns exactly (a located root would hand back its lower-order interpolant instead).
    return ARKStepEvolve(mem, t_end, y_, t_ret, settings.switch_mrp ? ARK_ONE_STEP : ARK_NORMAL);
  }
  void restart(double t, bool new_problem) override {
    // A new problem: ReInit re-estimates the first step and zeroes the counters. Within one:
    // Reset keeps the step size and the counters; a one-step method loses nothing there.
    if (new_problem) check(ARKStepReInit(mem, rhs_cb, nullptr, t, y_), "ARKStepReInit", t);
    else check(ARKStepReset(mem, t, y_), "ARKStepReset", t);
  }
  bool restart_zeroes_counters() const override { return false; }
  IntegratorStats counters() const override {
    long int steps = 0, nfe = 0, nfi = 0, netf = 0;
    ARKStepGetNumSteps(mem, &steps);
    ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
    ARKStepGetNumErrTestFails(mem, &netf);
    IntegratorStats s;
    s.steps = steps;
    s.rhs_evals = nfe;
    s.error_test_failures = netf;
    return s;
  }
  long long step_counter() const override {
    long int steps = 0;
    ARKStepGetNumSteps(mem, &steps);
    return steps;
  }
  void arm_roots(int n, const int* direction) override {
    check(ARKStepRootInit(mem, n, n > 0 ? roots_cb : nullptr), "ARKStepRootInit");
    if (n > 0) check(ARKStepSetRootDirection(mem, const_cast<int*>(direction)), "ARKStepSetRootDirection");
  }
  void root_info(int* found) override { check(ARKStepGetRootInfo(mem, found), "ARKStepGetRootInfo"); }

  static int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* self) { return static_cast<ArkodeDriver*>(self)->rhs(t, y, ydot); }
  static int roots_cb(realtype t, N_Vector y, realtype* g, void* self) { return static_cast<ArkodeDriver*>(self)->roots(t, y, g); }
  static void silent_error_handler(int, const char*, const char*, char*, void*) {}
};

}  // namespace

ArkodeIntegrator::ArkodeIntegrator(const RigidBody& body, const ArkodeSettings& settings)
    : SundialsIntegrator(body), settings_(settings) {
  settings_.validate();
  driver_ = std::make_unique<ArkodeDriver>(*this, settings_);
}

std::vector<std::pair<std::string, std::string>> ArkodeIntegrator::settings() const {
  return {{"method", std::string(erk_method_name(settings_.method))},
          {"rtol", number(settings_.rtol)},
          {"atol_sigma", number(settings_.atol_sigma_value())},
          {"atol_omega", number(settings_.atol_omega_value())},
          {"max_steps", std::to_string(settings_.max_steps)},
          {"max_total_steps", std::to_string(settings_.max_total_steps)},
          {"max_step_s", number(settings_.max_step_s)},
          {"fixed_step_s", number(settings_.fixed_step_s)},
          {"switch_mrp", settings_.switch_mrp ? "true" : "false"}};
}

}  // namespace marsatt
