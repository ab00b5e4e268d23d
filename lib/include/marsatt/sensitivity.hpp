#pragma once
// Exact discrete sensitivities of a run: the derivatives of what rk4, erk or splitting (lp2, lp4)
// compute, taken by a dual number (dual.hpp) through the same equations (equations.hpp) and the
// same steps, with sampled or (rk4, erk) continuous control. For an explicit RK scheme this
// equals integrating the variational equations with that scheme; for the splitting it is the
// tangent map of its steps. cvode's are CVODES' forward sensitivities, whose right-hand side is
// the dual number's.
#include <array>
#include <string_view>
#include <vector>

#include "marsatt/dynamics.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/simulation.hpp"

namespace marsatt {

inline constexpr int kSensitivityInputs = 14;
inline constexpr int kSensitivityOutputs = 13;

struct SensitivityName {
  std::string_view name;
  std::string_view unit;
  std::string_view what;
};

/// The inputs, the sweep's dispersion inputs about the scenario's values:
///   theta_BN0_1..3     [rad]   the initial attitude turned: [BN0] -> [R(theta)] [BN0]
///   omega_BN_B0_1..3   [rad/s] added to the initial rates
///   inertia_rel_1..3   [-]     each principal moment times (1 + p): the diagonal's entries, or
///                              the eigenvalues (ascending) about their axes
///   misalignment_1..3  [rad]   the principal axes turned: [I] -> [R(theta)] [I] [R(theta)]^T
///   K_rel, P_rel       [-]     the gains times (1 + p) (designed for the nominal inertia)
/// R(theta) is the rotation by |theta| about theta (Eigen's AngleAxis, as the sweep draws it).
const std::array<SensitivityName, kSensitivityInputs>& sensitivity_inputs();
/// The outputs at each checkpoint: sigma_BN_1..3, omega_BN_B_1..3 [rad/s], sigma_BR_1..3,
/// omega_BR_B_1..3 [rad/s], pointing_error_deg.
const std::array<SensitivityName, kSensitivityOutputs>& sensitivity_outputs();

using OutputVector = Eigen::Matrix<double, kSensitivityOutputs, 1>;
using Jacobian = Eigen::Matrix<double, kSensitivityOutputs, kSensitivityInputs>;

/// The recorded sample where a mode interval ends (the last one in its mode) or the run ends,
/// as the sweep's interval ends.
struct Checkpoint {
  double t = 0.0;
  Mode mode = Mode::sun;
  bool final = false;  ///< the run's last sample
  OutputVector value = OutputVector::Zero();
  Jacobian jacobian = Jacobian::Zero();  ///< d value / d inputs
};

struct SensitivityResult {
  std::vector<Checkpoint> checkpoints;
  PdGains gains;  ///< the nominal gains the relative K and P scale
  /// The nominal principal moments and axes inertia_rel_1..3 scale: moment k about axes_B.col(k),
  /// the principal axis nearest b_k (dynamics.hpp: principal_axes).
  PrincipalAxes principal;
};

/// Whether the run can be differentiated: rk4, erk or cvode (CVODES) with sampled or continuous
/// control, splitting lp2/lp4 with sampled control, no validate slip. Throws InvalidSetting naming
/// what cannot (arkode, splitting exact or with continuous control, the slips) and why. With
/// continuous control, cvode also refuses, when it happens, a tracking error passing 180 degrees
/// (the law's branch event).
void check_sensitivity_supported(const SimulationConfig& config, const IntegratorConfig& integrator);

/// The outputs and their exact derivatives at every checkpoint of the run. The dual run takes
/// the machine's widest vectors (AVX-512 where it has them, else AVX2); widest = false takes
/// AVX2's on every machine, the same bits (a test holds them to it).
SensitivityResult sensitivity(const SimulationConfig& config, const IntegratorConfig& integrator, bool widest = true);

/// The vectors the dual runs take on this machine: "AVX-512", "AVX2" or "baseline".
std::string_view sensitivity_vectors();

/// The same loop with double (no derivatives): the checkpoints' values, bit for bit those of
/// simulate() with the same integrator (a test holds them to it).
std::vector<Checkpoint> checkpoint_values(const SimulationConfig& config, const IntegratorConfig& integrator);

/// The outputs of one recorded sample (the definition the checkpoints use, for any sink).
OutputVector output_vector(const Sample& s);

/// A SampleSink that keeps the checkpoints' outputs (no derivatives) of a simulate() run.
class CheckpointRecorder final : public SampleSink {
 public:
  std::vector<Checkpoint> checkpoints;
  void begin(long long) override;
  void record(const Sample& s) override;
  void finish() override;

 private:
  Checkpoint last_;
  bool any_ = false;
};

}  // namespace marsatt
