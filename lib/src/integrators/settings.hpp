#pragma once
// The SUNDIALS integrators' settings and their checks, without SUNDIALS (private to the library):
// a build without SUNDIALS (the web page's) still reads, checks and names cvode and arkode settings.
#include <optional>
#include <string>

namespace marsatt::sundials {

std::string number(double v);  ///< "%.17g"

/// Default absolute tolerances. sigma is O(0.1-1), omega is O(1e-3) rad/s late in the mission,
/// so atol_sigma = 1e-2 rtol and atol_omega = 1e-4 rtol rad/s: neither ever dominates the
/// relative part (measured: looser ones miss the sampled-control truth by >1e-10 at rtol 1e-12).
inline double default_atol_sigma(double rtol) { return rtol * 1e-2; }
inline double default_atol_omega(double rtol) { return rtol * 1e-4; }

/// Shared checks of (rtol, atol_sigma, atol_omega); prefix names the settings ("cvode").
void validate_tolerances(const std::string& prefix, double rtol, const std::optional<double>& atol_sigma,
                         const std::optional<double>& atol_omega);

}  // namespace marsatt::sundials
