// Exact discrete sensitivities: the sampled-control loop of simulate(), written for any number
// type, run with Dual<14> for the derivatives and with double as the check that it is the same
// loop (checkpoint_values() equals simulate() bit for bit).
#include "marsatt/sensitivity.hpp"

#include <cmath>
#include <cstdio>
#include <tuple>
#include <type_traits>
#include <stdexcept>
#include <string>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <cstdlib>
#include <exception>

#include "integrators/erk_step.hpp"
#include "integrators/sundials.hpp"
#include "integrators/splitting_steps.hpp"
#include "marsatt/dual.hpp"
#include "marsatt/errors.hpp"
#include "marsatt/kinematics.hpp"

namespace marsatt {

namespace {

using eq::Mat3T;
using eq::StateT;
using eq::Vec3T;
using eq::Vec4T;
using D = Dual<kSensitivityInputs>;

// Where each input sits in the dual's derivative vector.
constexpr int kTheta = 0, kOmega = 3, kInertia = 6, kMisalignment = 9, kK = 12, kP = 13;

template <class T>
struct Body {
  Mat3T<T> inertia, inertia_inv;
  bool diagonal = false;
};

// A run's parameters in the number type T: the initial state, the body and the gains.
template <class T>
struct Params {
  StateT<T> x0;
  Body<T> body;
  T K, P;
};

// rk4 and erk with the fixed-step loop's conventions (fixed_step_impl.hpp): the input held over
// each step, the last step clipped, the MRP switch after each full step.
template <class T>
class RkStepper {
 public:
  RkStepper(const IntegratorConfig& ic, const Body<T>& body) : body_(body) {
    if (ic.kind == IntegratorKind::rk4) {
      dt_ = ic.rk4.dt_s;
      switch_mrp_ = ic.rk4.switch_mrp;
    } else {
      dt_ = ic.erk.dt_s;
      switch_mrp_ = ic.erk.switch_mrp;
      table_ = load_butcher_table(ic.erk.method);
      erk_ = true;
    }
  }
  void reset(const StateT<T>& x0) { x_ = x0; }
  const StateT<T>& state() const { return x_; }

  void advance(const Vec3T<T>& u, double t0, double t_end) {
    const auto f = [this, &u](double, const StateT<T>& y) {
      return eq::rigid_body_rate<T>(body_.inertia, body_.inertia_inv, body_.diagonal, y, u);
    };
    const StepPlan plan = StepPlan::of(t_end - t0, dt_);
    double t = t0;
    for (long long k = 0; k < plan.steps(); ++k) {
      const double h = plan.h(k, dt_);
      if (!erk_) {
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
          default: throw std::logic_error("sensitivity: no erk kernel for " + std::to_string(table_.stages) + " stages");
        }
      }
      t = plan.end_of(k, t0, dt_, t_end);
      if (switch_mrp_ && eq::beyond_short_set<T>(x_.template head<3>()))
        x_.template head<3>() = eq::mrp_shadow<T>(x_.template head<3>());
    }
  }

 private:
  const Body<T>& body_;
  double dt_ = 1.0;
  bool switch_mrp_ = true;
  bool erk_ = false;
  ButcherTable table_, scaled_;
  double scaled_h_ = 0.0;
  StateT<T> x_;
};

// splitting lp2 and lp4 as SplittingIntegrator::advance runs them in a sampled loop: the
// principal-frame momentum and beta(PN) carried from period to period, sigma_BN and omega_BN_B
// made from them at each control instant.
template <class T>
class SplitStepper {
 public:
  SplitStepper(const IntegratorConfig& ic, const Mat3T<T>& dcm_BP, const Vec3T<T>& moments,
               const std::array<int, 3>& axes, bool through_BP)
      : dt_(ic.splitting.dt_s),
        lp4_(ic.splitting.method == SplittingMethod::lp4),
        dcm_BP_(dcm_BP),
        moments_(moments),
        axes_(axes),
        through_BP_(through_BP),
        q_BP_(eq::dcm_to_quat<T>(dcm_BP)) {}
  void reset(const StateT<T>& x0) {
    x_ = x0;
    carried_ = false;
  }
  const StateT<T>& state() const { return x_; }

  void advance(const Vec3T<T>& u, double t0, double t_end) {
    if (!carried_) {
      q_ = split::quat_of_mrp<T>(x_.template head<3>());
      if (through_BP_) q_ = split::compose<T>(Vec4T<T>(q_BP_[0], -q_BP_[1], -q_BP_[2], -q_BP_[3]), q_);
      Pi_ = moments_.cwiseProduct(dcm_BP_.transpose() * x_.template tail<3>());
    }
    const Vec3T<T> u_P = dcm_BP_.transpose() * u;
    const auto kick_drift_kick = [&](double hh) {
      Pi_ += 0.5 * hh * u_P;
      split::strang<T>(axes_, hh, moments_, Pi_, q_);
      Pi_ += 0.5 * hh * u_P;
    };
    const auto [g1, g2] = split::triple_jump();
    const StepPlan plan = StepPlan::of(t_end - t0, dt_);
    for (long long k = 0; k < plan.steps(); ++k) {
      const double h = plan.h(k, dt_);
      if (!lp4_) {
        kick_drift_kick(h);
      } else {
        kick_drift_kick(g1 * h);
        kick_drift_kick(g2 * h);
        kick_drift_kick(g1 * h);
      }
    }
    const Vec4T<T> q_out = through_BP_ ? split::compose<T>(q_BP_, q_) : q_;
    x_.template head<3>() = split::short_mrp_of_quat<T>(Vec4T<T>(q_out / q_out.norm()));
    x_.template tail<3>() = dcm_BP_ * Pi_.cwiseQuotient(moments_);
    carried_ = true;
  }

 private:
  double dt_;
  bool lp4_;
  Mat3T<T> dcm_BP_;
  Vec3T<T> moments_;
  std::array<int, 3> axes_;
  bool through_BP_;
  Vec4T<T> q_BP_;
  StateT<T> x_;
  Vec4T<T> q_;
  Vec3T<T> Pi_;
  bool carried_ = false;
};

// cvode through CVODES' forward sensitivities, sampled control: the state integrated as
// CvodeIntegrator does (the same method, tolerances and settings; a restart at each control
// instant, where the held torque changes), and the 14 sensitivities beside it, staggered and in
// the error test. The sensitivity right-hand side is the dual number's: one dual evaluation of
// the rigid body at (y, S) with the held torque's dual gives J_x S + J_u du/dp + df/dp, all 14
// columns at once. The MRP switch is the root |sigma|^2 = 1 (as the adapter's); its jump carries
// the event time's own derivative (below).
class CvodesStepper {
 public:
  CvodesStepper(const CvodeSettings& s, const Body<D>& body) : s_(s), body_(body) {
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
    if (s.switch_mrp) {
      check(CVodeRootInit(mem_, 1, root_cb), "CVodeRootInit");
      int up = 1;
      check(CVodeSetRootDirection(mem_, &up), "CVodeSetRootDirection");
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

  void reset(const StateT<D>& x0) { x_ = x0; }
  const StateT<D>& state() const { return x_; }

  void advance(const Vec3T<D>& u, double t0, double t_end) {
    u_ = u;
    load(x_);
    restart(t0);
    double t = t0;
    while (t < t_end) {
      check(CVodeSetStopTime(mem_, t_end), "CVodeSetStopTime");
      const int flag = CVode(mem_, t_end, y_, &t, CV_NORMAL);
      if (latched_) std::rethrow_exception(latched_);
      if (flag < 0) throw CvodeError(flag_name(flag), t, "CVode");
      check(CVodeGetSens(mem_, &t, yS_), "CVodeGetSens");
      x_ = stored();
      if (flag == CV_ROOT_RETURN) {
        switch_set(t);
        load(x_);
        restart(t);
      }
    }
  }

 private:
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
  StateT<D> rate(const StateT<D>& x) const {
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
    const StateT<D> f_minus = rate(x_);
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
    const StateT<D> f_plus = rate(total);
    x_ = total;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < kSensitivityInputs; ++j) x_[i].d[j] -= f_plus[i].v * dt[static_cast<std::size_t>(j)];
    (void)t;
  }

  template <class F>
  int guarded(F&& f) noexcept {
    return sundials::latched_call(latched_, std::forward<F>(f));
  }
  static int rhs_cb(realtype, N_Vector y, N_Vector ydot, void* self) {
    auto* me = static_cast<CvodesStepper*>(self);
    return me->guarded([&] {
      State x;
      for (int i = 0; i < 6; ++i) x[i] = NV_Ith_S(y, i);
      Vec3 u;
      for (int i = 0; i < 3; ++i) u[i] = me->u_[i].v;
      Mat3 I, Iinv;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) I(r, c) = me->body_.inertia(r, c).v, Iinv(r, c) = me->body_.inertia_inv(r, c).v;
      const State f = eq::rigid_body_rate<double>(I, Iinv, false, x, u);
      for (int i = 0; i < 6; ++i) NV_Ith_S(ydot, i) = f[i];
    });
  }
  static int sens_cb(int, realtype, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* self, N_Vector, N_Vector) {
    auto* me = static_cast<CvodesStepper*>(self);
    return me->guarded([&] {
      StateT<D> x;
      for (int i = 0; i < 6; ++i) {
        x[i] = NV_Ith_S(y, i);
        for (int j = 0; j < kSensitivityInputs; ++j) x[i].d[j] = NV_Ith_S(yS[j], i);
      }
      const StateT<D> f = me->rate(x);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < kSensitivityInputs; ++j) NV_Ith_S(ySdot[j], i) = f[i].d[j];
    });
  }
  static int root_cb(realtype, N_Vector y, realtype* g, void*) {
    g[0] = NV_Ith_S(y, 0) * NV_Ith_S(y, 0) + NV_Ith_S(y, 1) * NV_Ith_S(y, 1) + NV_Ith_S(y, 2) * NV_Ith_S(y, 2) - 1.0;
    return 0;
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
  StateT<D> x_;
  Vec3T<D> u_ = Vec3T<D>::Zero();
};

template <class T>
struct CheckpointT {
  double t = 0.0;
  Mode mode = Mode::sun;
  bool final = false;
  std::array<T, kSensitivityOutputs> value;
};

template <class T>
std::array<T, kSensitivityOutputs> outputs_of(const StateT<T>& x, const eq::TrackingErrorT<T>& e) {
  std::array<T, kSensitivityOutputs> o;
  for (int i = 0; i < 3; ++i) {
    o[i] = x[i];
    o[3 + i] = x[3 + i];
    o[6 + i] = e.sigma_BR[i];
    o[9 + i] = e.omega_BR_B[i];
  }
  o[12] = eq::mrp_principal_angle<T>(e.sigma_BR) * 180.0 / kPi;  // rad_to_deg, as make_sample
  return o;
}

std::string at_time(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " at t = %.17g s", t);
  return buf;
}

// simulate()'s sampled loop (simulation.cpp) in T: the same instants, the same mode rules, the
// same equations; the sweep's interval ends (sweep_runner.cpp's CaseMetrics) as checkpoints.
template <class T, class Stepper>
std::vector<CheckpointT<T>> run(const SimulationConfig& cfg, const Params<T>& p, Stepper& stepper) {
  const ModeSelector modes(cfg.rules);
  const double tc = cfg.control_period_s, tf = cfg.final_time_s;
  const long long every = whole_multiple(cfg.output_interval_s, tc);
  const auto n_periods = static_cast<long long>(std::ceil(tf / tc - 1e-9));
  stepper.reset(p.x0);
  std::vector<CheckpointT<T>> out;
  CheckpointT<T> last;
  bool any = false;
  long long until_sample = 0;
  for (long long k = 0;; ++k) {
    const double t = std::min(static_cast<double>(k) * tc, tf);
    const MissionGeometry::At geo = cfg.geometry.at(t);
    const Mode mode = cfg.fixed_mode ? *cfg.fixed_mode : modes.select(geo);
    const StateT<T>& x = stepper.state();
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(value_of(x[i])))
        throw std::runtime_error(std::string(i < 3 ? "non-finite attitude sigma_BN" : "non-finite rate omega_BN_B") +
                                 at_time(t));
    const Mat3T<T> dcm_BN = eq::mrp_to_dcm<T>(x.template head<3>());
    const Reference ref = cfg.geometry.reference(mode, geo);
    const eq::TrackingErrorT<T> e = eq::tracking_error_from_dcm<T>(dcm_BN, x.template tail<3>(), ref);
    Vec3T<T> u = Vec3T<T>::Zero();
    if (cfg.law == ControlLaw::pd) u = eq::pd_torque<T>(p.K, p.P, e);
    if (cfg.law == ControlLaw::constant) u = cfg.constant_torque_B.cast<T>();
    const bool done = k >= n_periods;
    if (until_sample == 0 || done) {
      if (any && mode != last.mode) out.push_back(last);
      any = true;
      last = {t, mode, false, outputs_of<T>(x, e)};
      until_sample = every;
    }
    --until_sample;
    if (done) break;
    stepper.advance(u, t, std::min(static_cast<double>(k + 1) * tc, tf));
  }
  last.final = true;
  out.push_back(last);
  return out;
}

// The dual runs, cloned for the widest vector unit the machine has (GCC's target_clones picks
// one at load time): the 14 derivatives of each operation are loops the compiler vectorises,
// 2 doubles wide on baseline x86-64, 4 with AVX2 and 8 with AVX-512. flatten inlines the whole
// run into each clone; -ffp-contract=off (lib/CMakeLists.txt) keeps every clone's results the
// same bits as the baseline's.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define MARSATT_WIDEST_VECTORS __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), flatten))
#else
#define MARSATT_WIDEST_VECTORS
#endif
MARSATT_WIDEST_VECTORS std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p,
                                                            RkStepper<D>& s) {
  return run<D>(cfg, p, s);
}
MARSATT_WIDEST_VECTORS std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p,
                                                            SplitStepper<D>& s) {
  return run<D>(cfg, p, s);
}
template <class T, class Stepper>
std::vector<CheckpointT<T>> run_any(const SimulationConfig& cfg, const Params<T>& p, Stepper& s) {
  if constexpr (std::is_same_v<T, D>) return run_dual(cfg, p, s);
  else return run<T>(cfg, p, s);
}

// The body and principal frame in T from the nominal ones (double), and the steppers.
template <class T, class Make>
std::vector<CheckpointT<T>> run_with(const SimulationConfig& cfg, const IntegratorConfig& ic, const Params<T>& p,
                                     const Make& principal_frame) {
  if (ic.kind == IntegratorKind::splitting) {
    const SplittingIntegrator nominal(RigidBody(cfg.inertia_B), ic.splitting);
    const auto [dcm_BP, moments, through_BP] = principal_frame(nominal);
    SplitStepper<T> s(ic, dcm_BP, moments, nominal.axes(), through_BP);
    return run_any<T>(cfg, p, s);
  }
  if constexpr (std::is_same_v<T, D>) {
    if (ic.kind == IntegratorKind::cvode) {
      CvodesStepper s(ic.cvode, p.body);
      return run<T>(cfg, p, s);
    }
  }
  RkStepper<T> s(ic, p.body);
  return run_any<T>(cfg, p, s);
}

// The nominal run's parameters as double, exactly as simulate() makes them.
Params<double> nominal_params(const SimulationConfig& cfg) {
  const RigidBody body(cfg.inertia_B);
  const PdGains g = cfg.resolved_gains();
  Params<double> p;
  p.x0 = make_state(mrp_start_set(cfg.x0.head<3>(), cfg.x0.tail<3>()), cfg.x0.tail<3>());
  p.body = {body.inertia(), body.inertia_inv(), body.diagonal()};
  p.K = g.K;
  p.P = g.P;
  return p;
}

// R(theta) to first order about theta = 0, which is all a first derivative sees.
Mat3T<D> small_rotation(int first) {
  Vec3T<D> theta;
  for (int i = 0; i < 3; ++i) theta[i] = D::variable(0.0, first + i);
  return Mat3T<D>::Identity() + eq::tilde<D>(theta);
}

// The parameters as duals: the nominal values to the bit, the inputs' directions seeded.
Params<D> dual_params(const SimulationConfig& cfg, const Params<double>& nominal) {
  Params<D> p;
  // attitude: [BN0] -> R(theta) [BN0], in the start set the run begins from
  const Vec3 sigma0 = nominal.x0.head<3>();
  const Vec3T<D> sigma = eq::dcm_to_mrp<D>(Mat3T<D>(small_rotation(kTheta) * mrp_to_dcm(sigma0)));
  for (int i = 0; i < 3; ++i) {
    p.x0[i] = sigma[i];
    p.x0[i].v = sigma0[i];
    p.x0[3 + i] = D::variable(nominal.x0[3 + i], kOmega + i);
  }
  // inertia: the principal moments times (1 + f), then the axes turned by R(theta_m)
  const Mat3& I0 = cfg.inertia_B;
  Mat3T<D> I = Mat3T<D>::Zero();
  if (I0.isDiagonal(0.0)) {
    for (int i = 0; i < 3; ++i) {
      I(i, i) = I0(i, i);
      I(i, i).d[kInertia + i] = I0(i, i);
    }
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I0);
    Vec3T<D> moments;
    for (int i = 0; i < 3; ++i) {
      moments[i] = eig.eigenvalues()[i];
      moments[i].d[kInertia + i] = eig.eigenvalues()[i];
    }
    const Mat3& V = eig.eigenvectors();
    I = V * moments.asDiagonal() * V.transpose();
    I = (0.5 * (I + I.transpose())).eval();
  }
  const Mat3T<D> C = small_rotation(kMisalignment);
  I = (C * I * C.transpose()).eval();
  const Mat3& Iinv0 = nominal.body.inertia_inv;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c).v = I0(r, c);
  // d([I]^-1) = -[I]^-1 d[I] [I]^-1, direction by direction
  Mat3T<D> Iinv = Iinv0.cast<D>();
  for (int k = 0; k < kSensitivityInputs; ++k) {
    Mat3 dI;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) dI(r, c) = I(r, c).d[k];
    const Mat3 dIinv = -Iinv0 * dI * Iinv0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Iinv(r, c).d[k] = dIinv(r, c);
  }
  // The misalignment's derivatives make [I] non-diagonal: the full products (the same values).
  p.body = {I, Iinv, false};
  p.K = nominal.K;  // K (1 + K_rel): dK / dK_rel = K
  p.K.d[kK] = nominal.K;
  p.P = nominal.P;
  p.P.d[kP] = nominal.P;
  return p;
}

}  // namespace

const std::array<SensitivityName, kSensitivityInputs>& sensitivity_inputs() {
  static const std::array<SensitivityName, kSensitivityInputs> names = {{
      {"theta_BN0_1", "rad", "initial attitude, small rotation about b1"},
      {"theta_BN0_2", "rad", "initial attitude, small rotation about b2"},
      {"theta_BN0_3", "rad", "initial attitude, small rotation about b3"},
      {"omega_BN_B0_1", "rad/s", "initial rate, b1"},
      {"omega_BN_B0_2", "rad/s", "initial rate, b2"},
      {"omega_BN_B0_3", "rad/s", "initial rate, b3"},
      {"inertia_rel_1", "1", "principal moment 1, relative"},
      {"inertia_rel_2", "1", "principal moment 2, relative"},
      {"inertia_rel_3", "1", "principal moment 3, relative"},
      {"misalignment_1", "rad", "principal axes, small rotation about b1"},
      {"misalignment_2", "rad", "principal axes, small rotation about b2"},
      {"misalignment_3", "rad", "principal axes, small rotation about b3"},
      {"K_rel", "1", "attitude gain K, relative"},
      {"P_rel", "1", "rate gain P, relative"},
  }};
  return names;
}

const std::array<SensitivityName, kSensitivityOutputs>& sensitivity_outputs() {
  static const std::array<SensitivityName, kSensitivityOutputs> names = {{
      {"sigma_BN_1", "1", "attitude MRP"},
      {"sigma_BN_2", "1", "attitude MRP"},
      {"sigma_BN_3", "1", "attitude MRP"},
      {"omega_BN_B_1", "rad/s", "body rate"},
      {"omega_BN_B_2", "rad/s", "body rate"},
      {"omega_BN_B_3", "rad/s", "body rate"},
      {"sigma_BR_1", "1", "tracking error MRP"},
      {"sigma_BR_2", "1", "tracking error MRP"},
      {"sigma_BR_3", "1", "tracking error MRP"},
      {"omega_BR_B_1", "rad/s", "tracking rate error"},
      {"omega_BR_B_2", "rad/s", "tracking rate error"},
      {"omega_BR_B_3", "rad/s", "tracking rate error"},
      {"pointing_error_deg", "deg", "principal angle of sigma_BR"},
  }};
  return names;
}

void check_sensitivity_supported(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  const std::string kind(integrator_name(ic.kind));
  if (ic.kind == IntegratorKind::arkode)
    throw InvalidSetting("integrator.kind", "sensitivities are taken through rk4, erk, splitting (lp2, lp4) and cvode "
                                            "(CVODES); arkode is not one of them");
  if (ic.kind == IntegratorKind::splitting && ic.splitting.method == SplittingMethod::exact)
    throw InvalidSetting("integrator.method",
                         "sensitivities through splitting take lp2 or lp4: exact's Euler-Poinsot flow (elliptic "
                         "functions) is not written for the dual number");
  if (ic.kind == IntegratorKind::rk4 && ic.rk4.switch_in_stages)
    throw InvalidSetting("integrator.switch_mrp_in_stages", "sensitivities are not taken through validate's slips");
  if (cfg.timing != ControlTiming::sampled)
    throw InvalidSetting("control.timing", "sensitivities through " + kind + " take sampled control");
  if (cfg.sigma_BR_by_subtraction || cfg.segment_handoff_s > 0.0)
    throw InvalidSetting(cfg.sigma_BR_by_subtraction ? "control.sigma_BR" : "control.segment_handoff_s",
                         "sensitivities are not taken through validate's slips");
}

namespace {
// The steppers' principal frame: the nominal one (double), or turned by R(theta_m) with moments
// scaled (Dual).
struct NominalFrame {
  auto operator()(const SplittingIntegrator& s) const {
    return std::tuple<Mat3, Vec3, bool>(s.dcm_BP(), s.moments(), !s.principal_is_body());
  }
};
struct DualFrame {
  auto operator()(const SplittingIntegrator& s) const {
    Vec3T<D> moments;
    for (int i = 0; i < 3; ++i) {
      moments[i] = s.moments()[i];
      moments[i].d[kInertia + i] = s.moments()[i];
    }
    const Mat3T<D> dcm_BP = small_rotation(kMisalignment) * s.dcm_BP();
    return std::tuple<Mat3T<D>, Vec3T<D>, bool>(dcm_BP, moments, true);
  }
};
}  // namespace

SensitivityResult sensitivity(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  cfg.validate();
  ic.validate();
  check_sensitivity_supported(cfg, ic);
  const Params<double> nominal = nominal_params(cfg);
  const Params<D> p = dual_params(cfg, nominal);
  SensitivityResult r;
  r.gains = {nominal.K, nominal.P};
  for (const CheckpointT<D>& c : run_with<D>(cfg, ic, p, DualFrame{})) {
    Checkpoint out;
    out.t = c.t;
    out.mode = c.mode;
    out.final = c.final;
    for (int i = 0; i < kSensitivityOutputs; ++i) {
      out.value[i] = c.value[static_cast<std::size_t>(i)].v;
      for (int j = 0; j < kSensitivityInputs; ++j) out.jacobian(i, j) = c.value[static_cast<std::size_t>(i)].d[j];
    }
    r.checkpoints.push_back(out);
  }
  return r;
}

std::vector<Checkpoint> checkpoint_values(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  cfg.validate();
  ic.validate();
  check_sensitivity_supported(cfg, ic);
  if (ic.kind == IntegratorKind::cvode)
    throw InvalidSetting("integrator.kind", "the double loop runs rk4, erk and splitting (cvode runs its own adapter)");
  std::vector<Checkpoint> out;
  for (const CheckpointT<double>& c : run_with<double>(cfg, ic, nominal_params(cfg), NominalFrame{})) {
    Checkpoint o;
    o.t = c.t;
    o.mode = c.mode;
    o.final = c.final;
    for (int i = 0; i < kSensitivityOutputs; ++i) o.value[i] = c.value[static_cast<std::size_t>(i)];
    out.push_back(o);
  }
  return out;
}

OutputVector output_vector(const Sample& s) {
  OutputVector v;
  v << s.x, s.error.sigma_BR, s.error.omega_BR_B, s.pointing_error_deg;
  return v;
}

void CheckpointRecorder::begin(long long) {
  checkpoints.clear();
  any_ = false;
}

void CheckpointRecorder::record(const Sample& s) {
  if (any_ && s.mode != last_.mode) checkpoints.push_back(last_);
  any_ = true;
  last_.t = s.t;
  last_.mode = s.mode;
  last_.value = output_vector(s);
}

void CheckpointRecorder::finish() {
  if (!any_) return;
  last_.final = true;
  checkpoints.push_back(last_);
}

}  // namespace marsatt
