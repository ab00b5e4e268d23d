#pragma once
// marsatt validate, the comparison and the diagnosis: someone else's RK4 trajectory against the
// converged solution of the same sampled-control problem, a verdict (RK4's own truncation error,
// a modelling difference, or inconclusive at their printed precision), which MRP set they hold,
// and a diagnosis: the known slips of the course's problem, one or several at once.
// Every difference is the principal angle between two attitudes, whichever MRP set each holds.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marsatt/studies/defects.hpp"
#include "marsatt/studies/scenario.hpp"
#include "marsatt/studies/trajectory.hpp"

namespace marsatt::studies {

/// One known slip with its fitted parameter, as it is applied to a scenario.
struct Slip {
  std::string variant;              ///< a name of variant_names() (or no-mrp-switch)
  std::optional<double> parameter;  ///< h, dt or decimals where the slip has one (unrounded)
  std::string reading;              ///< finite differences: how [omega~] is read (empty: antisymmetric)
  bool roundoff = false;            ///< a central difference named for the size of its roundoff only
  /// "h = 0.1 s", "h = 0.01 s, vee reading", "decimals = 5", "h ~ 1e-04 s, roundoff" (empty: none)
  std::string detail() const;
};

/// A known slip tried alone on RK4 at their dt: its largest attitude difference from their data.
struct Variant {
  std::string name;          ///< mu-rates, stagewise-control, gmo-backward-fd, ...
  double max_error_rad = 0;  ///< infinity when it cannot run, or does not fit (no_fit says why)
  Slip fit;                  ///< the fitted slip (its parameter, reading)
  std::vector<double> interval_max_rad;  ///< with it, the largest difference in each mode interval
  std::string no_fit = "it cannot run";  ///< why max_error_rad is infinite
};

struct Interval {
  double t0, t1;
  std::string mode;
  double max_error_rad = 0.0, max_at_s = 0.0;   ///< theirs against the truth
  double max_rk4_difference_rad = 0.0;          ///< theirs against marsatt's RK4 at dt
  double max_residual_rad = 0.0;                ///< theirs against the diagnosed slips (0: none)
  std::size_t samples = 0;  ///< their samples in [t0, t1) (the last interval: [t0, t1]); 0: the maxima mean nothing
};

/// Which MRP set their samples hold, against the short set |sigma| <= 1.
struct MrpSets {
  /// short (every sample |sigma| <= 1) | shadow-after-crossing (one sample beyond 1 at each
  /// crossing, then the short set) | threshold (they switch beyond 1 + eps: runs of samples just
  /// beyond 1) | never (they stay on the set they start with: |sigma| well beyond 1, no switch)
  std::string convention = "short";
  std::size_t samples_off_short = 0;      ///< samples with |sigma| > 1 (beyond their resolution)
  std::optional<double> first_off_short_s;
  double largest_excess = 0.0;            ///< the largest |sigma| - 1 of those samples (0: none)
  std::optional<double> threshold;        ///< threshold: eps is at least this (largest_excess)
};

struct Validation {
  double dt_s = 1.0;
  double max_attitude_error_rad = 0.0, max_at_s = 0.0;
  std::optional<double> max_rate_error_rad_s;
  /// Where their file has rates: the largest difference of theirs from marsatt's RK4 at dt, and the
  /// tolerance at that sample (roundoff, its printed digits, a thousandth of RK4's own rate
  /// truncation); rates_differ: some sample beyond its own tolerance.
  std::optional<double> rate_rk4_difference_rad_s, rate_tolerance_rad_s;
  bool rates_differ = false;
  /// the noise their rates carry, as the spacing of a rounding that noisy (read as sigma's; 0:
  /// none seen, or no rates): part of each sample's rate resolution, with its printed digit
  double rate_noise = 0.0;
  /// What their rates look like when the attitudes agree and the rates do not: "degrees" (57.3x
  /// RK4's: deg/s read as rad/s), "zero", or "" (neither).
  std::string rate_reading;
  double truncation_error_rad = 0.0;   ///< marsatt's RK4 at dt against the truth, at their samples
  double rk4_difference_rad = 0.0;     ///< theirs against marsatt's RK4 at dt
  double tolerance_rad = 0.0;          ///< below this they are RK4 at dt (roundoff, printed digits)
  double digits_rad = 0.0;             ///< what their data's resolution alone allows (part of the tolerance)
  /// Their sigma's real resolution (review R4-02): the coarsest of its printed digits (quantum), the
  /// spacing of float32 values where every value is one, and the spacing of a rounding as noisy as
  /// the noise their samples carry; resolution_from names the one it is: "exact" (none of them),
  /// "printed digits", "float32", "noise".
  double sigma_resolution = 0.0;
  std::string resolution_from = "exact";
  /// their attitude columns (Trajectory::attitude): "sigma_BN", or "beta_BN" (a quaternion, read
  /// as the MRPs of the short set: no MRP set to read)
  std::string attitude = "sigma_BN";
  /// no-mrp-switch named from the sets: rerun (RK4 in the long set) because that brings the
  /// attitudes nearer theirs; false: their attitudes are a switching run's, left as they are
  bool no_mrp_switch_rerun = true;
  std::string verdict = "modelling";   ///< consistent | modelling | inconclusive
  bool consistent = false;             ///< verdict == consistent
  MrpSets mrp_set;
  /// Where and in what their step departs from the course's, from their own states, before any
  /// slip (issue 40): every file with rates on the control grid
  LocalDefects defects;
  /// The slips found, in the order found; empty when consistent or when none explains anything.
  std::vector<Slip> diagnosis;
  /// where the slips were found: "steps" (from the local defects, every step brought to its floor),
  /// "run" (the whole-run search), "" (no search)
  std::string diagnosis_from;
  double residual_rad = 0.0;           ///< the largest attitude difference left after them all
  bool explained = false;              ///< residual within the tolerance, and the set told apart (below)
  /// sets that fit as well as the diagnosis (a fitted radius at the written value next to it, the
  /// others refitted): their data cannot tell them apart, and neither explains it (issue 40.4)
  std::vector<std::vector<Slip>> equally_fitting;
  /// the largest attitude difference between the diagnosis's run and the nearest of those: a
  /// tolerance below it would tell them apart
  std::optional<double> told_apart_by_rad;
  /// per slip of the diagnosis, the mode intervals (from 0) it explains: within the tolerance with
  /// every slip found and beyond it without this one (the others as fitted; a lone slip: beyond it
  /// from RK4)
  std::vector<std::vector<std::size_t>> explains;
  /// the mode intervals (from 0) holding samples beyond the tolerance after every slip found
  /// (with no slip found: those beyond it from RK4)
  std::vector<std::size_t> unexplained_intervals;
  std::optional<std::string> best_variant;  ///< the first of the diagnosis
  std::vector<Variant> variants;  ///< each slip alone, tried only when not consistent (else empty)
  std::vector<Interval> intervals;
  std::optional<std::size_t> first_interval;  ///< where the difference from RK4 starts
  std::optional<std::size_t> residual_interval;  ///< where the unexplained residual is largest
  double residual_from_s = 0.0;   ///< there, the first sample above the tolerance
  // per sample, for --out and --plot
  std::vector<double> attitude_error, rate_error, rk4_difference, truncation, best_residual;
  std::vector<std::string> modes;
  std::vector<bool> shadow;  ///< their sample holds the shadow set (|sigma| > 1)
  std::string resolution_words() const;  ///< "float32 values, spacing 6e-08", "printed digits, last digit 1e-06", ...
  std::string verdict_text() const;
  std::string diagnosis_text() const;  ///< "likely slips: a + b (h = 1 s); together they explain ..."
  std::string slips_words() const;     ///< the diagnosis as the reports name it: "a + b (h = 1 s)"
  std::string slip_detail(const Slip& s) const;  ///< one slip's detail as the reports print it
};

/// Runs the truth, RK4 at dt and the variants at their sample times. InputError when dt does not
/// divide the scenario's control period or its control is not sampled.
Validation validate(const Scenario& scenario, const Trajectory& theirs, double dt_s);

/// The names of the variants the search tries, in the order they are tried (no-mrp-switch is
/// found from the MRP sets instead).
const std::vector<std::string>& variant_names();
/// The scenario with a variant applied (parameter: h, dt or decimals where it has one; for the
/// finite differences reading is how [omega~] is read, empty for antisymmetric).
Scenario with_variant(Scenario s, const std::string& name, double parameter, const std::string& reading = "");
/// The scenario with every slip applied, in order.
Scenario with_slips(Scenario s, const std::vector<Slip>& slips);
/// The values a person writes for a stated constant r0, each with its decimals: the candidates
/// of a constant-as-written slip (issue 40.5). Its last digit changed, dropped (rounded) or one
/// added; for a constant with no last digit (K = 1/180), rounded or cut short to 1 to 9
/// significant digits. r0 itself left out.
std::vector<std::pair<int, double>> written_values(double r0);

std::string validation_json(const Validation& v);
std::string validation_text(const Validation& v, const Trajectory& theirs);
std::string validation_csv(const Validation& v, const Trajectory& theirs);

}  // namespace marsatt::studies
