#pragma once
// The sensitivities' shared pieces (private to lib/src): the parameters in a number type T, the
// rk and splitting steppers, and simulate()'s sampled loop written for any T. The dual runs are
// instantiated in their own translation units, one per width (dual_avx2.cpp: D, dual_avx512.cpp:
// DWide) and cvodes.cpp, so that they compile side by side, each type's templates once;
// sensitivity.cpp holds the double runs and the API.
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../integrators/erk_step.hpp"
#include "../integrators/rk_stepper.hpp"
#include "../integrators/splitting_steps.hpp"
#include "marsatt/dual.hpp"
#include "marsatt/equations.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/mission.hpp"
#include "marsatt/sensitivity.hpp"

namespace marsatt::sensitivity_detail {

using eq::Mat3T;
using eq::StateT;
using eq::Vec3T;
using eq::Vec4T;
// The dual number in AVX2's chunks of 4 (every machine, and CVODES), and in AVX-512's chunks of 8
// for the machines that have it (dual.hpp: a chunk must be the vector unit's width).
using D = Dual<kSensitivityInputs, 4>;
using DWide = Dual<kSensitivityInputs, 8>;

// Where each input sits in the dual's derivative vector.
using marsatt::Body;
using marsatt::RkStepper;

constexpr int kTheta = 0, kOmega = 3, kInertia = 6, kMisalignment = 9, kK = 12, kP = 13;

// A run's parameters in the number type T: the initial state, the body and the gains.
template <class T>
struct Params {
  StateT<T> x0;
  Body<T> body;
  T K, P;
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
  static constexpr bool takes_law = false;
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

inline std::string at_time(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " at t = %.17g s", t);
  return buf;
}

// Continuous control in T (simulation.cpp's ContinuousPd): u inside the right-hand side; the mode
// and the quaternion branch of B/R are the law's state, updated after each step (fixed-step) or
// at each event (CVODES), from the values. Between updates sigma_BR follows that branch, so the
// torque is smooth. The gains are T (their derivatives), the frames double.
template <class T>
class ContinuousLawT {
 public:
  ContinuousLawT(const SimulationConfig& cfg, const T& K, const T& P) : cfg_(cfg), modes_(cfg.rules), K_(K), P_(P) {}

  Mode mode() const { return mode_; }
  Reference reference(const MissionGeometry::At& geo) const { return cfg_.geometry.reference(mode_, geo); }

  /// The tracking error on the current branch (sigma_BR may leave the short set until an update).
  eq::TrackingErrorT<T> branch_error(const Reference& ref, const StateT<T>& x) const {
    const Mat3T<T> dcm_BN = eq::mrp_to_dcm<T>(x.template head<3>());
    Vec4T<T> b = eq::dcm_to_quat<T>(Mat3T<T>(dcm_BN * ref.dcm_RN.transpose()));
    if (dot_of_values(b) < 0.0) b = -b;  // the branch: a choice made on the values
    return {b.template tail<3>() / (1.0 + b[0]), x.template tail<3>() - dcm_BN * ref.omega_RN_N};
  }
  Vec3T<T> torque(double t, const StateT<T>& x) const {
    switch (cfg_.law) {
      case ControlLaw::pd: return eq::pd_torque<T>(K_, P_, branch_error(reference(cfg_.geometry.at(t)), x));
      case ControlLaw::none: return Vec3T<T>::Zero();
      case ControlLaw::constant: return cfg_.constant_torque_B.cast<T>();
    }
    return Vec3T<T>::Zero();
  }
  /// The law's events (ContinuousPd::event_functions): the two mode switching functions, then
  /// beta0 of the branch, which crosses 0 where the principal angle of B/R passes 180 degrees.
  static constexpr int kEvents = 3;
  void event_functions(double t, const StateT<T>& x, double* g) const {
    const MissionGeometry::At geo = cfg_.geometry.at(t);
    if (cfg_.fixed_mode) {
      g[0] = g[1] = 1.0;
    } else {
      modes_.switching_functions(geo, g);
    }
    const Mat3T<T> dcm_BN = eq::mrp_to_dcm<T>(x.template head<3>());
    Vec4T<T> b = eq::dcm_to_quat<T>(Mat3T<T>(dcm_BN * reference(geo).dcm_RN.transpose()));
    if (dot_of_values(b) < 0.0) b = -b;
    g[2] = value_of(b[0]);
  }
  void update(double t, const StateT<T>& x) {
    const MissionGeometry::At geo = cfg_.geometry.at(t);
    mode_ = cfg_.fixed_mode ? *cfg_.fixed_mode : modes_.select(geo);
    const Vec4T<T> b = eq::dcm_to_quat<T>(Mat3T<T>(eq::mrp_to_dcm<T>(x.template head<3>()) * reference(geo).dcm_RN.transpose()));
    for (int i = 0; i < 4; ++i) branch_[i] = value_of(b[i]);
  }

 private:
  double dot_of_values(const Vec4T<T>& b) const {
    if constexpr (std::is_same_v<T, double>) {
      return b.dot(branch_);
    } else {
      Vec4 v;
      for (int i = 0; i < 4; ++i) v[i] = b[i].v;
      return v.dot(branch_);
    }
  }
  const SimulationConfig& cfg_;
  ModeSelector modes_;
  T K_, P_;
  Mode mode_ = Mode::sun;
  Vec4 branch_ = Vec4(1.0, 0.0, 0.0, 0.0);
};

// simulate()'s continuous loop in T: the stepper advanced from output time to output time with
// the law inside, the samples' tracking error on the law's branch brought to the short set.
template <class T, class Stepper>
std::vector<CheckpointT<T>> run_continuous(const SimulationConfig& cfg, const Params<T>& p, Stepper& stepper,
                                           ContinuousLawT<T>& law) {
  stepper.reset(p.x0);
  law.update(0.0, p.x0);
  const double dt_out = cfg.output_interval_s, tf = cfg.final_time_s;
  const auto n_out = static_cast<long long>(std::ceil(tf / dt_out - 1e-9));
  std::vector<CheckpointT<T>> out;
  CheckpointT<T> last;
  bool any = false;
  for (long long k = 0;; ++k) {
    const double t = std::min(static_cast<double>(k) * dt_out, tf);
    if (t > stepper.time()) stepper.advance_law(law, t);
    const StateT<T>& x = stepper.state();
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(value_of(x[i])))
        throw std::runtime_error(std::string(i < 3 ? "non-finite attitude sigma_BN" : "non-finite rate omega_BN_B") +
                                 at_time(t));
    const MissionGeometry::At geo = cfg.geometry.at(t);
    const eq::TrackingErrorT<T> branch = law.branch_error(law.reference(geo), x);
    const eq::TrackingErrorT<T> e{eq::mrp_short<T>(branch.sigma_BR), branch.omega_BR_B};
    if (any && law.mode() != last.mode) out.push_back(last);
    any = true;
    last = {t, law.mode(), false, outputs_of<T>(x, e)};
    if (k >= n_out) break;
  }
  last.final = true;
  out.push_back(last);
  return out;
}

// simulate()'s sampled loop (simulation.cpp) in T: the same instants, the same mode rules, the
// same equations; the sweep's interval ends (sweep_runner.cpp's CaseMetrics) as checkpoints.
template <class T, class Stepper>
std::vector<CheckpointT<T>> run(const SimulationConfig& cfg, const Params<T>& p, Stepper& stepper) {
  if constexpr (Stepper::takes_law) {
    if (cfg.timing == ControlTiming::continuous) {
      ContinuousLawT<T> law(cfg, p.K, p.P);
      return run_continuous<T>(cfg, p, stepper, law);
    }
  }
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

// The dual runs, in a translation unit per width: D's compiled for AVX2 (MARSATT_DUAL_AVX2) and
// called where the machine has it (avx2_lanes()), else for the baseline; DWide's compiled for
// AVX-512 (MARSATT_DUAL_AVX512) and called only where the machine has it (wide_lanes()).
std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, RkStepper<D, false>& s);
std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, RkStepper<D, true>& s);
std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, SplitStepper<D>& s);
std::vector<CheckpointT<D>> run_cvodes(const SimulationConfig& cfg, const CvodeSettings& s, const Params<D>& p);

// target compiles a function for one instruction set; flatten inlines the whole run into it, so
// that the dual's chunks stay in registers across operations (without it the runs take 2 to 6
// times as long: docs/sensitivity.md, "The dual type"). The baseline's run is run<D> as it
// stands, not flattened: a flattened copy for it was the largest of the three (its chunks of 4
// emulated in SSE2's pairs) and half of the dual runs' compile time (docs/reliability.md, "Build
// cost"), for machines that predate AVX2. -ffp-contract=off (lib/CMakeLists.txt) keeps every
// variant's results the baseline's bits. MARSATT_ONE_DUAL (lib/CMakeLists.txt) keeps the baseline
// alone.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(MARSATT_ONE_DUAL)
#define MARSATT_DUAL_AVX2 __attribute__((target("arch=x86-64-v3"), flatten))
#define MARSATT_DUAL_AVX512 __attribute__((target("arch=x86-64-v4"), flatten))
#define MARSATT_HAS_WIDE_DUAL 1
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, RkStepper<DWide, false>& s);
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, RkStepper<DWide, true>& s);
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, SplitStepper<DWide>& s);
#else
#define MARSATT_HAS_WIDE_DUAL 0
#endif

/// Whether this machine runs the AVX2 dual runs (x86-64-v3: AVX2, FMA, BMI2 and the rest).
bool avx2_lanes();

// Internal to each dual run's translation unit (a template with external linkage compiled for
// AVX2 would be a weak symbol that tests/batch_symbols.sh rightly refuses).
namespace {
#if MARSATT_HAS_WIDE_DUAL
template <class Stepper>
MARSATT_DUAL_AVX2 std::vector<CheckpointT<D>> run_avx2(const SimulationConfig& cfg, const Params<D>& p, Stepper& s) {
  return run<D>(cfg, p, s);
}
template <class Stepper>
MARSATT_DUAL_AVX512 std::vector<CheckpointT<DWide>> run_avx512(const SimulationConfig& cfg, const Params<DWide>& p,
                                                               Stepper& s) {
  return run<DWide>(cfg, p, s);
}
#endif

/// D's run on AVX2 where the machine has it, else on the baseline.
template <class Stepper>
std::vector<CheckpointT<D>> run_chosen(const SimulationConfig& cfg, const Params<D>& p, Stepper& s) {
#if MARSATT_HAS_WIDE_DUAL
  if (avx2_lanes()) return run_avx2(cfg, p, s);
#endif
  return run<D>(cfg, p, s);
}
}  // namespace

/// Whether this machine runs the AVX-512 dual runs (x86-64-v4: AVX-512 F, BW, CD, DQ and VL).
bool wide_lanes();

}  // namespace marsatt::sensitivity_detail
