#include "marsatt/integrators/splitting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "marsatt/errors.hpp"
#include "marsatt/integrators/fixed_step.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/kinematics.hpp"
#include "splitting_steps.hpp"

namespace marsatt {

namespace {

using split::compose;

Vec4 quat_of_mrp(const Vec3& s) { return split::quat_of_mrp<double>(s); }
Vec3 short_mrp_of_quat(const Vec4& q) { return split::short_mrp_of_quat<double>(q); }
void strang(const std::array<int, 3>& ax, double h, const Vec3& moments, Vec3& Pi, Vec4& q) {
  split::strang<double>(ax, h, moments, Pi, q);
}

}  // namespace

std::string_view splitting_method_name(SplittingMethod m) {
  switch (m) {
    case SplittingMethod::lp2: return "lp2";
    case SplittingMethod::lp4: return "lp4";
    case SplittingMethod::exact: return "exact";
  }
  return "?";
}

std::optional<SplittingMethod> splitting_method_from_name(std::string_view name) {
  for (SplittingMethod m : {SplittingMethod::lp2, SplittingMethod::lp4, SplittingMethod::exact})
    if (name == splitting_method_name(m)) return m;
  return std::nullopt;
}

namespace {
// "max-min-mid" -> the ranks (0 = min, 1 = mid, 2 = max), outermost first; nullopt when it is
// not a permutation of min, mid, max.
std::optional<std::array<int, 3>> parse_axis_order(const std::string& text) {
  std::array<int, 3> ranks{};
  std::size_t pos = 0;
  for (int n = 0; n < 3; ++n) {
    const std::size_t dash = text.find('-', pos);
    const std::string word = text.substr(pos, dash == std::string::npos ? std::string::npos : dash - pos);
    if (word == "min") ranks[n] = 0;
    else if (word == "mid") ranks[n] = 1;
    else if (word == "max") ranks[n] = 2;
    else return std::nullopt;
    if ((n < 2) != (dash != std::string::npos)) return std::nullopt;
    pos = dash + 1;
  }
  if (ranks[0] == ranks[1] || ranks[1] == ranks[2] || ranks[0] == ranks[2]) return std::nullopt;
  return ranks;
}
}  // namespace

void SplittingSettings::validate() const {
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    throw InvalidSetting("splitting.dt_s", "splitting step dt must be a finite number > 0, got " + std::to_string(dt_s));
  if (!parse_axis_order(axis_order))
    throw InvalidSetting("splitting.axis_order", "splitting axis_order must be min, mid and max in some order joined "
                                                 "by '-' (e.g. max-min-mid), got \"" + axis_order + "\"");
}

SplittingIntegrator::SplittingIntegrator(const RigidBody& body, const SplittingSettings& settings)
    : Integrator(body), settings_(settings) {
  settings_.validate();
  const Mat3& I = body.inertia();
  principal_is_body_ = I.isDiagonal(0.0);
  if (principal_is_body_) {
    dcm_BP_ = Mat3::Identity();
    moments_ = I.diagonal();
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
    dcm_BP_ = eig.eigenvectors();
    if (dcm_BP_.determinant() < 0.0) dcm_BP_.col(2) = -dcm_BP_.col(2);
    moments_ = eig.eigenvalues();
  }
  q_BP_ = dcm_to_quat(dcm_BP_);
  std::array<int, 3> by_size = {0, 1, 2};  // principal axes from the smallest moment up
  std::stable_sort(by_size.begin(), by_size.end(), [&](int a, int b) { return moments_[a] < moments_[b]; });
  const std::array<int, 3> ranks = *parse_axis_order(settings_.axis_order);
  for (int n = 0; n < 3; ++n) axes_[n] = by_size[ranks[n]];
}

SplittingIntegrator::~SplittingIntegrator() = default;  // EulerPoinsot complete here

std::vector<std::pair<std::string, std::string>> SplittingIntegrator::settings() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", settings_.dt_s);
  return {{"method", std::string(splitting_method_name(settings_.method))},
          {"dt_s", buf},
          {"axis_order", settings_.axis_order}};
}

void SplittingIntegrator::reset(double t0, const State& x0) {
  t_ = t0;
  x_ = x0;
  stats_ = {};
  max_rate_squared_ = 0.0;
  carried_ = false;
  free_.reset();
}

void SplittingIntegrator::set_law(ContinuousLaw* law) {
  if (law != nullptr)
    throw std::invalid_argument("splitting takes sampled control only (a torque held over each step), not a continuous law");
  law_ = nullptr;
}

// The exact free flow for h from beta(BN) and omega_BN_B. The solution is started at the
// identity attitude, so it gives the body's turn [B(t) B(0)] and the step's rounding is that of
// a turn, not of the whole attitude's round trip through a DCM. While no torque acts, the
// steps continue one solution from the start of that torque-free stretch (the exact flow
// composes: Phi_h o Phi_h = Phi_2h), so a torque-free run is the closed form evaluated at each
// step's time and no rounding accumulates from step to step.
void SplittingIntegrator::free_flow(double h, bool torque_free, Vec4& q_BN, Vec3& omega_BN_B) {
  if (!(torque_free && free_ && h == free_h_)) {
    free_ = std::make_unique<EulerPoinsot>(body_.inertia(), make_state(Vec3::Zero(), omega_BN_B));
    free_h_ = h;
    free_steps_ = 0;
    free_q0_ = q_BN;
    free_turn_ = Vec4(1.0, 0.0, 0.0, 0.0);
  }
  ++free_steps_;
  const State x = free_->state(static_cast<double>(free_steps_) * h);
  // beta(B(t) B(0)), followed continuously (the short set's quaternion flips at a half turn)
  Vec4 turn = quat_of_mrp(x.head<3>());
  if (turn.dot(free_turn_) < 0.0) turn = -turn;
  free_turn_ = turn;
  q_BN = compose(turn, free_q0_);  // beta(B(t) B(0)) beta(B(0) N)
  omega_BN_B = x.tail<3>();
  if (!torque_free) free_.reset();
}

void SplittingIntegrator::advance(double t_end) {
  if (t_end < t_) throw std::invalid_argument("splitting: cannot advance backwards in time");
  const double dt = settings_.dt_s;
  const bool exact = settings_.method == SplittingMethod::exact;
  // lp2, lp4: the steps run on the principal-frame momentum Pi_P and the attitude quaternion
  // beta(PN), followed continuously; sigma_BN (short set) and omega_BN_B are made from them at
  // the end. A short-set switch is a sign change of beta(BN)'s scalar part.
  // The quaternion and the rate are carried over from the last advance when the state is still
  // the one it handed back, so that a run advanced one control period at a time does not round
  // the attitude through sigma_BN at every period.
  const bool carry = carried_ && x_ == x_out_;
  Vec4 q = quat_of_mrp(x_.head<3>());  // beta(BN), beta0 >= 0
  if (!principal_is_body_) q = compose(Vec4(q_BP_[0], -q_BP_[1], -q_BP_[2], -q_BP_[3]), q);
  Vec3 Pi = moments_.cwiseProduct(dcm_BP_.transpose() * x_.tail<3>());
  if (carry && !exact) {
    q = q_carry_;
    Pi = v_carry_;
  }
  const Vec3 u_P = dcm_BP_.transpose() * u_held_;
  auto scalar_BN = [&](const Vec4& q_PN) { return principal_is_body_ ? q_PN[0] : compose(q_BP_, q_PN)[0]; };
  double beta0 = scalar_BN(q);
  // exact: beta(BN) and omega_BN_B, the torque's rate change per second I^-1 u / 2
  Vec4 q_BN = carry && exact ? q_carry_ : quat_of_mrp(x_.head<3>());
  Vec3 omega_B = carry && exact ? v_carry_ : Vec3(x_.tail<3>());
  const Vec3 dw_half = exact ? Vec3(body_.inertia().ldlt().solve(0.5 * u_held_)) : Vec3::Zero();
  const bool torque_free = u_held_.isZero(0.0);
  if (exact) beta0 = q_BN[0];
  if (exact && !carry) free_.reset();
  auto kick_drift_kick = [&](double hh) {
    Pi += 0.5 * hh * u_P;
    strang(axes_, hh, moments_, Pi, q);
    Pi += 0.5 * hh * u_P;
  };
  const auto [g1, g2] = split::triple_jump();  // Yoshida
  const double t0 = t_;
  const StepPlan plan = StepPlan::of(t_end - t0, dt);  // by index: no sliver steps
  for (long long k = 0; k < plan.steps(); ++k) {
    const double h = plan.h(k, dt);
    if (exact) {
      // kick h/2, the exact free flow for h, kick h/2, all in the body frame; beta(BN) followed
      // continuously, as for lp2 and lp4
      max_rate_squared_ = std::max(max_rate_squared_, omega_B.squaredNorm());
      if (!omega_B.allFinite())
        throw std::runtime_error("splitting exact: non-finite rate at t = " + std::to_string(t_) + " s");
      if (torque_free) {
        free_flow(h, true, q_BN, omega_B);
      } else {  // the triple jump of kick-drift-kick: order 4 with the torque
        for (const double g : {g1, g2, g1}) {
          omega_B += dw_half * (g * h);
          free_flow(g * h, false, q_BN, omega_B);
          omega_B += dw_half * (g * h);
        }
      }
      if ((q_BN[0] < 0.0) != (beta0 < 0.0)) ++stats_.mrp_switches;
      beta0 = q_BN[0];
    } else {
      max_rate_squared_ = std::max(max_rate_squared_, Pi.cwiseQuotient(moments_).squaredNorm());
      if (settings_.method == SplittingMethod::lp2) {
        kick_drift_kick(h);
      } else {  // the triple jump: gamma1 + gamma2 + gamma1 = 1, symmetric, order 4
        kick_drift_kick(g1 * h);
        kick_drift_kick(g2 * h);
        kick_drift_kick(g1 * h);
      }
      const double b0 = scalar_BN(q);
      if ((b0 < 0.0) != (beta0 < 0.0)) ++stats_.mrp_switches;
      beta0 = b0;
    }
    t_ = plan.end_of(k, t0, dt, t_end);
    ++stats_.steps;
  }
  t_ = std::max(t_, t_end);
  if (exact) {
    x_.head<3>() = short_mrp_of_quat(q_BN / q_BN.norm());
    x_.tail<3>() = omega_B;
    q_carry_ = q_BN;
    v_carry_ = omega_B;
  } else {
    const Vec4 q_out = principal_is_body_ ? q : compose(q_BP_, q);
    x_.head<3>() = short_mrp_of_quat(q_out / q_out.norm());
    x_.tail<3>() = dcm_BP_ * Pi.cwiseQuotient(moments_);
    q_carry_ = q;
    v_carry_ = Pi;
  }
  x_out_ = x_;
  carried_ = true;
  stats_.max_step_rotation_rad = std::sqrt(max_rate_squared_) * dt;
}

}  // namespace marsatt
