#pragma once
// marsatt sweep: many runs from one file (a scenario plus [sweep]), dispersed and gridded,
// threaded, and with MPI spread over ranks. Case i's inputs depend only on (seed, i).
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace marsatt::app {

/// A scalar or per-axis dispersion: normal (width = standard deviation) or uniform (width =
/// half-width around the scenario's value).
struct Law {
  enum class Kind { none, normal, uniform };
  Kind kind = Kind::none;
  Vec3 width = Vec3::Zero();
  bool active() const { return kind != Kind::none; }
};

struct Dispersion {
  bool sigma_BN0_uniform = false;      ///< a uniformly random initial attitude
  double sigma_BN0_sigma_deg = 0.0;    ///< else a normal rotation (per axis) about the scenario's
  Law omega_deg_s;                     ///< initial rate, per axis [deg/s]
  Law inertia_rel;                     ///< each principal moment times (1 + draw)
  double inertia_misalignment_sigma_deg = 0.0;  ///< principal axes turned by a normal rotation
  Law gains_rel;                       ///< K and P each times (1 + draw)
  std::vector<double> control_periods_s;  ///< one of these, uniformly (empty: the scenario's)
};

struct GridAxis {
  std::string key;                  ///< "section.key"
  std::vector<std::string> labels;  ///< each value as written, for the CSV and the summary
};

struct SweepSpec {
  std::string source;
  long long cases = 100;  ///< dispersed cases per grid point
  std::uint64_t seed = 1;
  Dispersion dispersion;
  std::vector<GridAxis> grid;                  ///< file order; the last key varies fastest
  std::vector<Scenario> points;                ///< one scenario per grid point, validated
  std::vector<std::vector<std::string>> point_labels;  ///< the grid values of each point
  long long total_cases() const { return static_cast<long long>(points.size()) * cases; }
};

/// Loads and checks a spec; every error is one InputError line naming the key.
SweepSpec load_sweep(const std::string& path);
SweepSpec parse_sweep(const std::string& text, const std::string& name);
/// A commented example spec (`marsatt sweep --example`); it parses.
std::string example_sweep();

/// The reference each case is measured against (`--truth KIND[:METHOD]`).
struct TruthSpec {
  std::string integrator;      ///< KIND[:METHOD]
  std::optional<double> dt_s;  ///< fixed-step truth: default the control period / 8
  std::optional<double> rtol;  ///< adaptive truth: default 1e-12
};

/// What one case drew and measured.
struct CaseResult {
  long long index = 0;  ///< point * cases + case
  Vec3 sigma_BN0 = Vec3::Zero();
  Vec3 omega_BN_B0_deg_s = Vec3::Zero();
  Mat3 inertia_kg_m2 = Mat3::Zero();
  double K = 0.0, P = 0.0, control_period_s = 0.0;
  double final_pointing_error_deg = 0.0;
  std::vector<double> pointing_error_end_deg;  ///< at the end of each mode interval
  double energy_rel_change = 0.0;              ///< (T_f - T_0) / T_0
  double momentum_rel_change = 0.0;            ///< (|H_f| - |H_0|) / |H_0|
  double max_attitude_error_rad = 0.0;         ///< against the truth (NaN without one)
  long long rhs_evals = 0, steps = 0;
};

/// The scenario of case `index` with its dispersion applied, and what it drew.
Scenario dispersed_scenario(const SweepSpec& spec, long long index);
/// Runs one case (and its truth). Pure: the same spec and index give the same bits.
CaseResult run_case(const SweepSpec& spec, const std::optional<TruthSpec>& truth, long long index);

/// A case that failed: "case I (grid point G, case C): what". input_error: the dispersed
/// scenario was invalid (else the run failed).
class CaseError : public std::runtime_error {
 public:
  CaseError(const std::string& what, long long case_index, bool is_input_error)
      : std::runtime_error(what), index(case_index), input_error(is_input_error) {}
  long long index;
  bool input_error;
};

/// Runs the given cases on `threads` threads; results in the order of `indices`. progress is
/// called from this thread with the number done, now and then. A failing case stops the run;
/// the lowest failing index is thrown as a CaseError.
std::vector<CaseResult> run_cases(const SweepSpec& spec, const std::optional<TruthSpec>& truth,
                                  const std::vector<long long>& indices, int threads,
                                  const std::function<void(long long done)>& progress = {});

/// What holding every case's result and its CSV takes on the process that writes them: each
/// case's CaseResult, its packed numbers (gathered under MPI) and its CSV row at 24 bytes a
/// number (shortest round-trip doubles run to 17 digits and a sign, exponent and comma).
double sweep_memory_bytes(const SweepSpec& spec);
/// Refuses, before anything runs, a sweep whose results would not fit in `memory_bytes`
/// (default: this machine's physical memory), naming both and what to do.
void check_sweep_fits(const SweepSpec& spec, double memory_bytes = 0.0);

/// Checks the truth settings against every grid point before anything runs.
void check_truth(const SweepSpec& spec, const TruthSpec& truth);

/// The per-case CSV (results sorted by index, all of them).
std::string sweep_csv(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth);
/// Percentiles of each metric per grid point.
std::string sweep_summary(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth);
/// The distribution of the error (truth error, else the final pointing error) per grid point.
void plot_sweep(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth,
                const std::string& png_path);

/// A case as doubles and back, for gathering across MPI ranks.
void pack(const CaseResult& r, std::vector<double>& out);
CaseResult unpack(const double*& p);

}  // namespace marsatt::app
