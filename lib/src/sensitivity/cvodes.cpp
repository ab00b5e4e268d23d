// cvode's sensitivities: CVODES' forward sensitivities beside the adapter's CVODE setup, with the
// dual number's sensitivity right-hand side.
#include <cstdlib>
#include <exception>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include "../integrators/sundials.hpp"
#include "loop.hpp"
#include "marsatt/errors.hpp"

namespace marsatt::sensitivity_detail {

namespace {

// cvode through CVODES' forward sensitivities, sampled control: the state integrated as
// CvodeIntegrator does (the same method, tolerances and settings; a restart at each control
// instant, where the held torque changes), and the 14 sensitivities beside it, staggered and in
// the error test. The sensitivity right-hand side is the dual number's: one dual evaluation of
// the rigid body at (y, S) with the held torque's dual gives J_x S + J_u du/dp + df/dp, all 14
// columns at once. The MRP switch is the root |sigma|^2 = 1 (as the adapter's); its jump carries
// the event time's own derivative (below).
class CvodesStepper {
 public:
  // law, law_v: continuous control's law in D (the sensitivities' right-hand side) and its twin
  // in double (the state's right-hand side and the events); nullptr for sampled control.
  CvodesStepper(const CvodeSettings& s, const Body<D>& body, ContinuousLawT<D>* law = nullptr,
                ContinuousLawT<double>* law_v = nullptr)
      : s_(s), body_(body), law_(law), law_v_(law_v) {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("cvodes: could not create a context");
    y_ = N_VNew_Serial(6, ctx_);
    abstol_ = N_VNew_Serial(6, ctx_);
    yS_ = N_VCloneVectorArray(kSensitivityInputs, y_);
    if (y_ == nullptr || abstol_ == nullptr || yS_ == nullptr) throw std::runtime_error("cvodes: could not create vectors");
    for (int i = 0; i < 6; ++i) NV_Ith_S(abstol_, i) = i < 3 ? s.atol_sigma_value() : s.atol_omega_value();
    for (int j = 0; j < kSensitivityInputs; ++j) N_VConst(0.0, yS_[j]);
    N_VConst(0.0, y_);
    const bool adams = s.method == CvodeMethod::adams;
    const sundials::CvodeParts parts =
        sundials::make_cvode(s, ctx_, y_, abstol_, rhs_cb, this, [this](int flag, const char* where) { check(flag, where); });
    mem_ = parts.mem;
    nls_ = parts.nls;
    A_ = parts.A;
    ls_ = parts.ls;
    check(CVodeSensInit(mem_, kSensitivityInputs, CV_STAGGERED, sens_cb, yS_), "CVodeSensInit");
    // The error test's scale of each input (EE tolerances: atol / pbar): radians, rad/s, relative.
    double pbar[kSensitivityInputs];
    for (int j = 0; j < kSensitivityInputs; ++j) pbar[j] = j >= 3 && j < 6 ? 1e-3 : 1.0;
    check(CVodeSetSensParams(mem_, nullptr, pbar, nullptr), "CVodeSetSensParams");
    check(CVodeSensEEtolerances(mem_), "CVodeSensEEtolerances");
    check(CVodeSetSensErrCon(mem_, SUNTRUE), "CVodeSetSensErrCon");
    if (adams) {
      nls_sens_ = SUNNonlinSol_FixedPointSens(kSensitivityInputs, y_, 0, ctx_);
      check(CVodeSetNonlinearSolverSensStg(mem_, nls_sens_), "CVodeSetNonlinearSolverSensStg");
    }
    // The roots, as the adapter arms them: |sigma|^2 = 1 growing (the MRP switch), then the law's
    // events in either direction.
    n_roots_ = (s.switch_mrp ? 1 : 0) + (law_ != nullptr ? ContinuousLawT<D>::kEvents : 0);
    if (n_roots_ > 0) {
      std::vector<int> dir(static_cast<std::size_t>(n_roots_), 0);
      if (s.switch_mrp) dir[0] = 1;
      check(CVodeRootInit(mem_, n_roots_, root_cb), "CVodeRootInit");
      check(CVodeSetRootDirection(mem_, dir.data()), "CVodeSetRootDirection");
    }
  }
  ~CvodesStepper() {
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (nls_sens_) SUNNonlinSolFree(nls_sens_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (mem_) CVodeFree(&mem_);
    if (yS_) N_VDestroyVectorArray(yS_, kSensitivityInputs);
    if (abstol_) N_VDestroy(abstol_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  CvodesStepper(const CvodesStepper&) = delete;
  CvodesStepper& operator=(const CvodesStepper&) = delete;

  static constexpr bool takes_law = true;
  void reset(const StateT<D>& x0) {
    x_ = x0;
    t_ = 0.0;
    started_ = false;
  }
  double time() const { return t_; }

  // Continuous control: from the stepper's time to t_end with the law inside. The mode events
  // depend on t alone (their times have no derivative), so the sensitivities pass them
  // unchanged; the MRP switch takes its jump (switch_set); the branch event, where the tracking
  // error passes 180 degrees and the torque jumps, is refused (its jump needs the event time's
  // derivative through the moving reference, which is not written).
  void advance_law(ContinuousLawT<D>& law, double t_end) {
    if (!started_) {
      law_v_->update(t_, values(x_));
      load(x_);
      restart(t_);
      started_ = true;
    }
    while (t_ < t_end) {
      if (step_to(t_end, &t_) == CV_ROOT_RETURN) {
        std::vector<int> found(static_cast<std::size_t>(n_roots_), 0);
        check(CVodeGetRootInfo(mem_, found.data()), "CVodeGetRootInfo");
        if (found.back() != 0)
          throw std::runtime_error(
              "sensitivities through cvode with continuous control: the tracking error passes 180 degrees" + at_time(t_) +
              " (the law's branch event, where the torque jumps), whose sensitivity jump is not taken; rk4 or erk "
              "differentiate it");
        if (s_.switch_mrp && found[0] != 0) switch_set(t_);
        law.update(t_, x_);
        law_v_->update(t_, values(x_));
        load(x_);
        restart(t_);
      }
    }
    t_ = t_end;
  }
  const StateT<D>& state() const { return x_; }

  void advance(const Vec3T<D>& u, double t0, double t_end) {
    t_ = t_end;
    u_ = u;
    load(x_);
    restart(t0);
    double t = t0;
    while (t < t_end) {
      if (step_to(t_end, &t) == CV_ROOT_RETURN) {
        switch_set(t);
        load(x_);
        restart(t);
      }
    }
  }

 private:
  // One CVode call toward t_end (stopping there, or at a root): *t is where it stopped, x_ the
  // state and sensitivities there; returns CVode's flag (CV_ROOT_RETURN at a root).
  int step_to(double t_end, double* t) {
    check(CVodeSetStopTime(mem_, t_end), "CVodeSetStopTime");
    const int flag = CVode(mem_, t_end, y_, t, CV_NORMAL);
    if (latched_) std::rethrow_exception(latched_);
    if (flag < 0) throw CvodeError(flag_name(flag), *t, "CVode");
    check(CVodeGetSens(mem_, t, yS_), "CVodeGetSens");
    x_ = stored();
    return flag;
  }
  // The state and its sensitivities as one dual vector, and back.
  StateT<D> stored() const {
    StateT<D> x;
    for (int i = 0; i < 6; ++i) {
      x[i] = NV_Ith_S(y_, i);
      for (int j = 0; j < kSensitivityInputs; ++j) x[i].d[j] = NV_Ith_S(yS_[j], i);
    }
    return x;
  }
  void load(const StateT<D>& x) {
    for (int i = 0; i < 6; ++i) {
      NV_Ith_S(y_, i) = x[i].v;
      for (int j = 0; j < kSensitivityInputs; ++j) NV_Ith_S(yS_[j], i) = x[i].d[j];
    }
  }
  void restart(double t) {
    check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    check(CVodeSensReInit(mem_, CV_STAGGERED, yS_), "CVodeSensReInit");
  }
  static State values(const StateT<D>& x) {
    State v;
    for (int i = 0; i < 6; ++i) v[i] = x[i].v;
    return v;
  }
  // The dual right-hand side at time t: the held torque, or the law's (continuous control).
  StateT<D> rate(const StateT<D>& x, double t = 0.0) const {
    if (law_ != nullptr) return eq::rigid_body_rate<D>(body_.inertia, body_.inertia_inv, false, x, law_->torque(t, x));
    return eq::rigid_body_rate<D>(body_.inertia, body_.inertia_inv, false, x, u_);
  }
  // At the root t*(p) of g = |sigma|^2 - 1 the set switches, sigma+ = shadow(sigma-). The state
  // there as a function of the inputs is x(t*(p), p), whose derivative is S- + f- dt*/dp with
  // dt*/dp = -(dg/dx S-) / (dg/dx f-): the shadow map applied to that, less f+ dt*/dp, is the
  // sensitivity after the switch (the jump with its event-time term). For this switch the
  // event-time term cancels: a change of set is a change of chart of one trajectory, so
  // f+ = D(shadow) f-, and the jump is D(shadow) S-. The general form stays, for events that are
  // not changes of chart.
  void switch_set(double t) {
    const StateT<D> f_minus = rate(x_, t);
    std::array<double, kSensitivityInputs> dt{};
    double g_f = 0.0;
    for (int i = 0; i < 3; ++i) g_f += 2.0 * x_[i].v * f_minus[i].v;
    for (int j = 0; j < kSensitivityInputs; ++j) {
      double g_s = 0.0;
      for (int i = 0; i < 3; ++i) g_s += 2.0 * x_[i].v * x_[i].d[j];
      dt[static_cast<std::size_t>(j)] = -g_s / g_f;
    }
    StateT<D> total = x_;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < kSensitivityInputs; ++j) total[i].d[j] += f_minus[i].v * dt[static_cast<std::size_t>(j)];
    total.head<3>() = eq::mrp_shadow<D>(Vec3T<D>(total.head<3>()));
    const StateT<D> f_plus = rate(total, t);
    x_ = total;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < kSensitivityInputs; ++j) x_[i].d[j] -= f_plus[i].v * dt[static_cast<std::size_t>(j)];
  }

  template <class F>
  int guarded(F&& f) noexcept {
    return sundials::latched_call(latched_, std::forward<F>(f));
  }
  static int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<CvodesStepper*>(self);
    return me->guarded([&] {
      State x;
      for (int i = 0; i < 6; ++i) x[i] = NV_Ith_S(y, i);
      Vec3 u;
      if (me->law_v_ != nullptr) u = me->law_v_->torque(t, x);
      else
        for (int i = 0; i < 3; ++i) u[i] = me->u_[i].v;
      Mat3 I, Iinv;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) I(r, c) = me->body_.inertia(r, c).v, Iinv(r, c) = me->body_.inertia_inv(r, c).v;
      const State f = eq::rigid_body_rate<double>(I, Iinv, false, x, u);
      for (int i = 0; i < 6; ++i) NV_Ith_S(ydot, i) = f[i];
    });
  }
  static int sens_cb(int, realtype t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* self, N_Vector, N_Vector) {
    auto* me = static_cast<CvodesStepper*>(self);
    return me->guarded([&] {
      StateT<D> x;
      for (int i = 0; i < 6; ++i) {
        x[i] = NV_Ith_S(y, i);
        for (int j = 0; j < kSensitivityInputs; ++j) x[i].d[j] = NV_Ith_S(yS[j], i);
      }
      const StateT<D> f = me->rate(x, t);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < kSensitivityInputs; ++j) NV_Ith_S(ySdot[j], i) = f[i].d[j];
    });
  }
  static int root_cb(realtype t, N_Vector y, realtype* g, void* self) {
    auto* me = static_cast<CvodesStepper*>(self);
    return me->guarded([&] {
      int k = 0;
      if (me->s_.switch_mrp)
        g[k++] = NV_Ith_S(y, 0) * NV_Ith_S(y, 0) + NV_Ith_S(y, 1) * NV_Ith_S(y, 1) + NV_Ith_S(y, 2) * NV_Ith_S(y, 2) - 1.0;
      if (me->law_v_ != nullptr) {
        State x;
        for (int i = 0; i < 6; ++i) x[i] = NV_Ith_S(y, i);
        me->law_v_->event_functions(t, x, g + k);
      }
    });
  }
  static std::string flag_name(int flag) {
    char* name = CVodeGetReturnFlagName(flag);
    std::string out = name != nullptr ? name : "CV_UNKNOWN";
    std::free(name);
    return out;
  }
  void check(int flag, const char* where) const {
    if (flag < 0) throw CvodeError(flag_name(flag), 0.0, where);
  }

  CvodeSettings s_;
  const Body<D>& body_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, abstol_ = nullptr;
  N_Vector* yS_ = nullptr;
  void* mem_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr, nls_sens_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  std::exception_ptr latched_;
  ContinuousLawT<D>* law_ = nullptr;
  ContinuousLawT<double>* law_v_ = nullptr;
  int n_roots_ = 0;
  StateT<D> x_;
  double t_ = 0.0;
  bool started_ = false;
  Vec3T<D> u_ = Vec3T<D>::Zero();
};

}  // namespace

std::vector<CheckpointT<D>> run_cvodes(const SimulationConfig& cfg, const CvodeSettings& s, const Params<D>& p) {
  if (cfg.timing == ControlTiming::continuous) {
    // The law run_continuous drives (in D) is the one the stepper's sensitivities see: the loop
    // is written out here so that both hold the same law.
    ContinuousLawT<D> law(cfg, p.K, p.P);
    ContinuousLawT<double> law_v(cfg, p.K.v, p.P.v);
    CvodesStepper stepper(s, p.body, &law, &law_v);
    return run_continuous<D>(cfg, p, stepper, law);
  }
  CvodesStepper stepper(s, p.body);
  return run<D>(cfg, p, stepper);
}

}  // namespace marsatt::sensitivity_detail
