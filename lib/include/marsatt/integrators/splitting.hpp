#pragma once
// splitting: Lie-Poisson splitting of the free rigid body (McLachlan 1993; Reich 1994;
// Dullweber, Leimkuhler & McLachlan 1997; Hairer, Lubich & Wanner, GNI VII.5), with the held
// torque as kicks. Each principal-axis term H_i = Pi_i^2 / (2 I_i) of the energy has an exact
// flow: the body momentum Pi and the attitude turn about axis i by h Pi_i / I_i. |H| and the
// inertial momentum N_H are kept to roundoff, the energy error stays bounded.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "marsatt/integrator.hpp"

namespace marsatt {

class EulerPoinsot;

enum class SplittingMethod {
  lp2,    ///< Strang composition A_a(h/2) A_b(h/2) A_c(h) A_b(h/2) A_a(h/2): order 2
  lp4,    ///< Yoshida's triple jump of the kick-drift-kick Strang step: order 4
  /// the exact Euler-Poinsot flow between the torque's kicks (Celledoni et al. 2008): with a
  /// torque, Yoshida's triple jump of kick h/2 - flow h - kick h/2 (order 4); without, the flow
  exact,
};
std::string_view splitting_method_name(SplittingMethod m);
std::optional<SplittingMethod> splitting_method_from_name(std::string_view name);

struct SplittingSettings {
  SplittingMethod method = SplittingMethod::lp2;
  double dt_s = 1.0;  ///< step h [s], > 0; must divide the control period
  /// The principal axes in the Strang composition, outermost first, by the size of their
  /// moment: "min", "mid", "max" in some order, e.g. "min-max-mid" (the default: the smallest
  /// energy error of the six on the capstone body, measured in docs/integrators.md).
  std::string axis_order = "min-max-mid";
  void validate() const;  ///< throws InvalidSetting naming the bad setting
};

/// Fixed step, held input only (a continuous law is refused): the torque u_B, constant in the
/// body over the step, enters as two half kicks of the momentum. A non-diagonal inertia runs
/// in its principal frame, rotated once at construction. The state handed back after each
/// advance is sigma_BN (short set) and omega_BN_B.
class SplittingIntegrator final : public Integrator {
 public:
  SplittingIntegrator(const RigidBody& body, const SplittingSettings& settings);
  ~SplittingIntegrator() override;

  std::string name() const override { return "splitting"; }
  std::vector<std::pair<std::string, std::string>> settings() const override;
  double required_step_s() const override { return settings_.dt_s; }
  void reset(double t0, const State& x0) override;
  void hold_input(const Vec3& u_B) override { u_held_ = u_B; }
  /// Throws std::invalid_argument for a law: splitting takes sampled (held) torques only.
  void set_law(ContinuousLaw* law) override;
  void advance(double t_end) override;

  /// The axis order as principal-axis indices (0, 1, 2 of the principal frame), outermost first.
  const std::array<int, 3>& axes() const { return axes_; }
  /// The principal frame the steps run in: [BP] (axes as columns, det +1) and the moments.
  const Mat3& dcm_BP() const { return dcm_BP_; }
  const Vec3& moments() const { return moments_; }
  bool principal_is_body() const { return principal_is_body_; }

 private:
  void free_flow(double h, bool torque_free, Vec4& q_BN, Vec3& omega_BN_B);  // exact: the free flow for h
  SplittingSettings settings_;
  Mat3 dcm_BP_;              // principal axes as columns (det +1); identity for a diagonal [I]
  Vec4 q_BP_;                // the same as a quaternion
  bool principal_is_body_;   // [I] diagonal: P = B
  Vec3 moments_;             // principal moments I_P
  std::array<int, 3> axes_;  // axis order of the Strang composition, outermost first
  double max_rate_squared_ = 0.0;
  // carried between advances while the state is the one handed back (x_out_)
  bool carried_ = false;
  State x_out_;
  Vec4 q_carry_;  // beta(PN) for lp2 and lp4, beta(BN) for exact
  Vec3 v_carry_;  // Pi_P for lp2 and lp4, omega_BN_B for exact
  // exact: the torque-free stretch's solution, its step, the steps taken and its start beta(BN)
  std::unique_ptr<EulerPoinsot> free_;
  double free_h_ = 0.0;
  long long free_steps_ = 0;
  Vec4 free_q0_;
  Vec4 free_turn_;  // the last beta(B(t) B(0)), to follow its sign
};

}  // namespace marsatt
