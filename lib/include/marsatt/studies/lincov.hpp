#pragma once
// Sensitivities of a scenario and the linear covariance (LinCov) of a sweep spec, checked
// against its Monte Carlo: the derivatives (sensitivity.hpp) times the spec's normal dispersions.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "marsatt/sensitivity.hpp"
#include "marsatt/studies/sweep_spec.hpp"

namespace marsatt::studies {

/// The scenario's exact sensitivities; InputError (one line naming the key) when its integrator,
/// control or slips cannot be differentiated.
SensitivityResult scenario_sensitivity(const Scenario& s);

/// The Jacobian tables, one per checkpoint (outputs x inputs).
std::string sensitivity_text(const SensitivityResult& r, const std::string& label, const std::string& integrator);
nlohmann::ordered_json sensitivity_json(const SensitivityResult& r, const std::string& label,
                                        const std::string& integrator);
/// One row per checkpoint and output: t,mode,output,value,d_<input>...
std::string sensitivity_csv(const SensitivityResult& r);

using InputVector = Eigen::Matrix<double, kSensitivityInputs, 1>;

/// The inputs' standard deviations in the sensitivity inputs' units, from the spec's normal
/// dispersions, as the sweep applies them to the grid point `point` (0 where not dispersed, and
/// for K_rel and P_rel where its law is not pd: the sweep disperses the gains of pd only).
/// InputError for what is not a linear neighbourhood: a uniform law, the uniform attitude, a list
/// of control periods.
InputVector input_sigmas(const Dispersion& d, const Scenario& point);

/// One checkpoint's linear covariance: each output's standard deviation and each input's share
/// of its variance (J_ij^2 s_j^2 / sum_k J_ik^2 s_k^2; a row of zeros where the variance is 0).
struct LinCovCheckpoint {
  double t = 0.0;
  Mode mode = Mode::sun;
  bool final = false;
  OutputVector nominal = OutputVector::Zero();
  OutputVector sigma = OutputVector::Zero();
  Jacobian share = Jacobian::Zero();
  /// The pointing error is the norm of sigma_BR: linear in the inputs only while sigma_BR's
  /// spread across its nominal direction (from its LinCov covariance) is below a tenth of its
  /// nominal size; a spread along it moves the norm linearly.
  bool pointing_error_linear = true;
};

/// The Monte Carlo's sample statistics of the same outputs over the spec's cases at a point.
struct MonteCarloCheckpoint {
  OutputVector mean = OutputVector::Zero();
  OutputVector sigma = OutputVector::Zero();  ///< sample standard deviation (n - 1)
};

struct LinCov {
  std::size_t point = 0;  ///< the grid point
  InputVector input_sigma = InputVector::Zero();
  std::vector<LinCovCheckpoint> checkpoints;
};

/// The LinCov of grid point `point`: the nominal scenario's sensitivities and the spec's sigmas.
LinCov lincov(const SweepSpec& spec, std::size_t point);
/// The same outputs from the spec's dispersed cases at `point` (simulate() runs, on `threads`).
/// A case whose dispersed scenario is invalid (a wide inertia law's non-positive moment) throws
/// its InputError, or with `skipped` is left out and counted there.
std::vector<MonteCarloCheckpoint> monte_carlo(const SweepSpec& spec, std::size_t point, int threads,
                                              long long* skipped = nullptr);

/// LinCov 1 sigma and 3 sigma beside the Monte Carlo's (3 sigma: three sample standard
/// deviations), their ratio, and the error budget: each input's share of each output's variance.
std::string lincov_text(const SweepSpec& spec, const LinCov& l, const std::vector<MonteCarloCheckpoint>* mc);
nlohmann::ordered_json lincov_json(const SweepSpec& spec, const LinCov& l, const std::vector<MonteCarloCheckpoint>* mc);

}  // namespace marsatt::studies
