#pragma once
// arkode: SUNDIALS ARKODE explicit Runge-Kutta with error control on the same tables as erk,
// behind an RAII adapter like CVODE's. SUNDIALS headers stay in arkode.cpp.
#include <memory>
#include <optional>
#include <string>

#include "marsatt/integrators/erk.hpp"
#include "marsatt/integrators/sundials_integrator.hpp"

namespace marsatt {

struct ArkodeSettings {
  /// dopri5 by default: on the mission, whose 1 s control updates cap the step, the fewest
  /// stages win (measured: a fifth of CVODE's wall time at rtol 1e-12, see docs/results.md).
  ErkMethod method = ErkMethod::dopri5;
  double rtol = 1e-10;
  std::optional<double> atol_sigma;  ///< default 1e-2 rtol (as CVODE)
  std::optional<double> atol_omega;  ///< rad/s; default 1e-4 rtol
  long max_steps = 100000;           ///< per call to ARKStepEvolve (one advance between stops)
  long long max_total_steps = 10000000;  ///< per run (since reset)
  double max_step_s = 0.0;           ///< 0: unlimited
  /// > 0: fixed steps of this size without error control (convergence studies); 0: adaptive.
  double fixed_step_s = 0.0;
  /// Switch sigma to the shadow set after each internal step when |sigma| > 1 (as RK4 does).
  bool switch_mrp = true;

  double atol_sigma_value() const;
  double atol_omega_value() const;
  void validate() const;  ///< throws InvalidSetting naming the bad setting
};

/// An ARKODE failure: the flag's name (ARKStepGetReturnFlagName) and the time it happened.
class ArkodeError : public SolverError {
 public:
  ArkodeError(const std::string& flag_name, double t, const std::string& where)
      : SolverError("arkode", flag_name, t, where) {}
};

/// ARKStep with no implicit part. (ERKStep in SUNDIALS 6.4.1 treats every table whose last
/// node is c = 1 as first-same-as-last, so Verner 8_5_6 and Fehlberg 13_7_8 lose order there;
/// fixed in 6.7.0. ARKStep does not have the bug: the order tests check it.) A changed input
/// is an ARKStepReset, which keeps the step size; a new problem is a ReInit. Continuous-control
/// events are located roots: ARKODE returns its Hermite interpolant there (degree 5 here).
class ArkodeIntegrator final : public SundialsIntegrator {
 public:
  ArkodeIntegrator(const RigidBody& body, const ArkodeSettings& settings);

  std::string name() const override { return "arkode"; }
  std::vector<std::pair<std::string, std::string>> settings() const override;

 private:
  ArkodeSettings settings_;
};

}  // namespace marsatt
