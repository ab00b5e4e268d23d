#pragma once
// marsatt validate, the comparison and the diagnosis: someone else's RK4 trajectory against the converged solution of the same
// sampled-control problem, a verdict (RK4's own truncation error, or a modelling difference),
// and a diagnosis among the known slips of the course's problem.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "marsatt/studies/scenario.hpp"
#include "marsatt/studies/trajectory.hpp"

namespace marsatt::studies {

/// The known slips of the course's problem, each a scenario option.
struct Variant {
  std::string name;          ///< mu-rates, stagewise-control, gmo-backward-fd, ...
  double max_error_rad = 0;  ///< its largest attitude difference from their data
  std::string parameter;     ///< the fitted h or dt, when it has one ("h = 0.01 s")
  double value = 0.0;        ///< that h or dt [s], unrounded (0: none)
};

struct Interval {
  double t0, t1;
  std::string mode;
  double max_error_rad = 0.0, max_at_s = 0.0;   ///< theirs against the truth
  double max_rk4_difference_rad = 0.0;          ///< theirs against marsatt's RK4 at dt
};

struct Validation {
  double dt_s = 1.0;
  double max_attitude_error_rad = 0.0, max_at_s = 0.0;
  std::optional<double> max_rate_error_rad_s;
  double truncation_error_rad = 0.0;   ///< marsatt's RK4 at dt against the truth, at their samples
  double rk4_difference_rad = 0.0;     ///< theirs against marsatt's RK4 at dt
  double tolerance_rad = 0.0;          ///< below this they are RK4 at dt (roundoff, printed digits)
  bool consistent = false;
  std::optional<std::string> best_variant;
  std::vector<Variant> variants;  ///< tried only when not consistent (else empty)
  std::vector<Interval> intervals;
  std::optional<std::size_t> first_interval;  ///< where the difference from RK4 starts
  // per sample, for --out and --plot
  std::vector<double> attitude_error, rate_error, rk4_difference, truncation, best_residual;
  std::vector<std::string> modes;
  std::string verdict_text() const;
};

/// Runs the truth, RK4 at dt and every variant at their sample times.
Validation validate(const Scenario& scenario, const Trajectory& theirs, double dt_s);

/// The names of the variants, in the order they are tried.
const std::vector<std::string>& variant_names();
/// The scenario with a variant applied (parameter: h or dt where it has one).
Scenario with_variant(Scenario s, const std::string& name, double parameter);

std::string validation_json(const Validation& v);
std::string validation_text(const Validation& v, const Trajectory& theirs);
std::string validation_csv(const Validation& v, const Trajectory& theirs);

}  // namespace marsatt::studies
