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

#include "integrators/erk_step.hpp"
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
  if (ic.kind == IntegratorKind::cvode || ic.kind == IntegratorKind::arkode)
    throw InvalidSetting("integrator.kind", "sensitivities are taken through rk4, erk and splitting (lp2, lp4); " +
                                                kind + " is not one of them");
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
