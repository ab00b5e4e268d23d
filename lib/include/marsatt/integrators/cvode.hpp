#pragma once
// The CVODE propagator: the same right-hand side as RK4 behind an RAII SUNDIALS adapter.
// SUNDIALS headers stay in cvode.cpp.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "marsatt/integrators/sundials_integrator.hpp"

namespace marsatt {

enum class CvodeMethod {
  adams,  ///< Adams-Moulton with the fixed-point nonlinear solver (non-stiff; the default)
  bdf,    ///< BDF with Newton and a dense linear solver
};

struct CvodeSettings {
  CvodeMethod method = CvodeMethod::adams;
  double rtol = 1e-10;
  /// Absolute tolerances per component. Unset, they scale with rtol and each component's size:
  /// atol_sigma = 1e-2 rtol and atol_omega = 1e-4 rtol rad/s (the reason is in sundials.hpp).
  std::optional<double> atol_sigma;
  std::optional<double> atol_omega;  ///< rad/s
  long max_steps = 100000;           ///< per call to CVode (one advance between stops)
  long long max_total_steps = 10000000;  ///< per run (since reset): bounds the wall time (~20 s)
  int max_order = 0;                 ///< 0: the method's maximum (12 Adams, 5 BDF)
  double max_step_s = 0.0;           ///< 0: unlimited
  bool analytic_jacobian = true;     ///< BDF only; with a continuous law CVODE's difference quotient is used
  bool switch_mrp = true;            ///< root |sigma|^2 = 1 -> shadow set; false keeps the unswitched set

  double atol_sigma_value() const;
  double atol_omega_value() const;
  void validate() const;  ///< throws std::invalid_argument naming the bad setting
};

std::string_view method_name(CvodeMethod m);
std::optional<CvodeMethod> method_from_name(std::string_view name);

/// A CVODE failure: the flag's name (CVodeGetReturnFlagName) and the time it happened.
class CvodeError : public SolverError {
 public:
  CvodeError(const std::string& flag_name, double t, const std::string& where)
      : SolverError("cvode", flag_name, t, where) {}
};

class CvodeIntegrator final : public SundialsIntegrator {
 public:
  CvodeIntegrator(const RigidBody& body, const CvodeSettings& settings);

  std::string name() const override { return "cvode"; }
  std::vector<std::pair<std::string, std::string>> settings() const override;

 private:
  CvodeSettings settings_;
};

}  // namespace marsatt
