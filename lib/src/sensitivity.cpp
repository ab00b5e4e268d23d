// Exact discrete sensitivities: simulate()'s loops for sampled and continuous control
// (sensitivity/loop.hpp), run with Dual<14, W> for the derivatives (each width's dual runs in their
// own translation unit under sensitivity/) and with double, here, as the check that they are the
// same loops (checkpoint_values() equals simulate() bit for bit).
#include "marsatt/sensitivity.hpp"

#include <tuple>
#include <type_traits>

#include "marsatt/dynamics.hpp"
#include "marsatt/errors.hpp"
#include "sensitivity/loop.hpp"

namespace marsatt {

namespace {

using namespace sensitivity_detail;

template <class T>
constexpr bool is_dual = !std::is_same_v<T, double>;

template <class T, class Stepper>
std::vector<CheckpointT<T>> run_any(const SimulationConfig& cfg, const Params<T>& p, Stepper& s) {
  if constexpr (is_dual<T>) return run_dual(cfg, p, s);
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
  if (ic.kind == IntegratorKind::cvode) {
    if constexpr (std::is_same_v<T, D>) return run_cvodes(cfg, ic.cvode, p);
    else throw std::logic_error("sensitivity: cvode runs with the default dual");
  }
  if (ic.kind == IntegratorKind::erk) {
    RkStepper<T, true> s(ic, p.body);
    return run_any<T>(cfg, p, s);
  }
  RkStepper<T, false> s(ic, p.body);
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
template <class Dx>
Mat3T<Dx> small_rotation(int first) {
  Vec3T<Dx> theta;
  for (int i = 0; i < 3; ++i) theta[i] = Dx::variable(0.0, first + i);
  return Mat3T<Dx>::Identity() + eq::tilde<Dx>(theta);
}

// The parameters as duals: the nominal values to the bit, the inputs' directions seeded.
template <class D>
Params<D> dual_params(const SimulationConfig& cfg, const Params<double>& nominal) {
  Params<D> p;
  // attitude: [BN0] -> R(theta) [BN0] = (I - [(-theta)~]) [BN0], the body turned by -theta, so
  // d sigma = 1/4 B(sigma0) (-theta) (the kinematics for a turn -theta), in the set the run starts
  // from: B holds in either set, where a DCM -> MRP map returns Shepperd's set, which on the unit
  // sphere can be the other one (and would negate the derivative's tangential part).
  const Vec3 sigma0 = nominal.x0.head<3>();
  Vec3T<D> minus_theta;
  for (int i = 0; i < 3; ++i) minus_theta[i] = D::variable(0.0, kTheta + i) * -1.0;
  const Vec3T<D> d_sigma = eq::mrp_rate<D>(sigma0.cast<D>(), minus_theta);
  for (int i = 0; i < 3; ++i) {
    p.x0[i] = d_sigma[i];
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
  } else {  // moment k: the one about the principal axis nearest b_k (principal_axes)
    const PrincipalAxes axes = principal_axes(I0);
    Vec3T<D> moments;
    for (int i = 0; i < 3; ++i) {
      moments[i] = axes.moments[i];
      moments[i].d[kInertia + i] = axes.moments[i];
    }
    const Mat3& V = axes.axes_B;
    I = V * moments.asDiagonal() * V.transpose();
    I = (0.5 * (I + I.transpose())).eval();
  }
  const Mat3T<D> C = small_rotation<D>(kMisalignment);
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
      {"theta_BN0_1", "rad", "initial attitude: the body turned by -theta_BN0_1 about b1 ([BN0] -> (I + [theta~]) [BN0])"},
      {"theta_BN0_2", "rad", "initial attitude: the body turned by -theta_BN0_2 about b2 ([BN0] -> (I + [theta~]) [BN0])"},
      {"theta_BN0_3", "rad", "initial attitude: the body turned by -theta_BN0_3 about b3 ([BN0] -> (I + [theta~]) [BN0])"},
      {"omega_BN_B0_1", "rad/s", "initial rate, b1"},
      {"omega_BN_B0_2", "rad/s", "initial rate, b2"},
      {"omega_BN_B0_3", "rad/s", "initial rate, b3"},
      {"inertia_rel_1", "1", "the principal moment about the principal axis nearest b1, times (1 + inertia_rel_1)"},
      {"inertia_rel_2", "1", "the principal moment about the principal axis nearest b2, times (1 + inertia_rel_2)"},
      {"inertia_rel_3", "1", "the principal moment about the principal axis nearest b3, times (1 + inertia_rel_3)"},
      {"misalignment_1", "rad", "the principal axes turned by +misalignment_1 about b1 ([I] -> C [I] C^T, C = I + [m~])"},
      {"misalignment_2", "rad", "the principal axes turned by +misalignment_2 about b2 ([I] -> C [I] C^T, C = I + [m~])"},
      {"misalignment_3", "rad", "the principal axes turned by +misalignment_3 about b3 ([I] -> C [I] C^T, C = I + [m~])"},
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
  if (cfg.timing != ControlTiming::sampled && ic.kind == IntegratorKind::splitting)
    throw InvalidSetting("control.timing", "sensitivities through splitting take sampled control (rk4, erk and cvode "
                                           "take continuous control too)");
  if (cfg.sigma_BR_by_subtraction || cfg.segment_handoff_s > 0.0 || cfg.reference_offset_s != 0.0 || cfg.mode_per_stage)
    throw InvalidSetting(cfg.sigma_BR_by_subtraction       ? "control.sigma_BR"
                         : cfg.segment_handoff_s > 0.0     ? "control.segment_handoff_s"
                         : cfg.reference_offset_s != 0.0   ? "control.reference_offset_steps"
                                                           : "control.stage_mode",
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
template <class D>
struct DualFrame {
  auto operator()(const SplittingIntegrator& s) const {
    // the splitting's moments in the eigen solver's order; inertia_rel_k is the moment about the
    // principal axis nearest b_k, as for the other integrators
    const std::array<int, 3> axis = nearest_body_axes(s.dcm_BP());
    Vec3T<D> moments;
    for (int i = 0; i < 3; ++i) {
      moments[i] = s.moments()[i];
      moments[i].d[kInertia + axis[static_cast<std::size_t>(i)]] = s.moments()[i];
    }
    const Mat3T<D> dcm_BP = small_rotation<D>(kMisalignment) * s.dcm_BP();
    return std::tuple<Mat3T<D>, Vec3T<D>, bool>(dcm_BP, moments, true);
  }
};
}  // namespace

namespace {
// The outputs and derivatives of the dual run in D's lanes.
template <class D>
SensitivityResult dual_result(const SimulationConfig& cfg, const IntegratorConfig& ic, const Params<double>& nominal) {
  const Params<D> p = dual_params<D>(cfg, nominal);
  SensitivityResult r;
  r.gains = {nominal.K, nominal.P};
  r.principal = principal_axes(cfg.inertia_B);
  for (const CheckpointT<D>& c : run_with<D>(cfg, ic, p, DualFrame<D>{})) {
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
}  // namespace

bool sensitivity_detail::wide_lanes() {
#if MARSATT_HAS_WIDE_DUAL
  // the level the wide runs are compiled for (loop.hpp), as avx2_lanes() asks for AVX2's
  static const bool has = __builtin_cpu_supports("x86-64-v4");
  return has;
#else
  return false;
#endif
}

bool sensitivity_detail::avx2_lanes() {
#if MARSATT_HAS_WIDE_DUAL
  static const bool has = __builtin_cpu_supports("x86-64-v3");
  return has;
#else
  return false;
#endif
}

std::string_view sensitivity_vectors() {
  if (wide_lanes()) return "AVX-512";
  if (avx2_lanes()) return "AVX2";
  return "baseline";
}

SensitivityResult sensitivity(const SimulationConfig& cfg, const IntegratorConfig& ic, bool widest) {
  cfg.validate();
  ic.validate();
  check_sensitivity_supported(cfg, ic);
  const Params<double> nominal = nominal_params(cfg);
#if MARSATT_HAS_WIDE_DUAL
  if (widest && ic.kind != IntegratorKind::cvode && wide_lanes()) return dual_result<DWide>(cfg, ic, nominal);
#else
  (void)widest;
#endif
  return dual_result<D>(cfg, ic, nominal);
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
