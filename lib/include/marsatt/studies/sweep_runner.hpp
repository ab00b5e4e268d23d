#pragma once
// marsatt sweep, the runner: each case run (with its truth) on a pool of threads, the results
// in case order. Pure: the same spec and index give the same bits on any thread or rank count.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "marsatt/studies/sweep_spec.hpp"

namespace marsatt::studies {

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

/// How the cases run: one at a time (scalar), or W at a time in the SIMD lanes of the batch
/// engine (marsatt/batch.hpp), which gives the same bits. A case the batch engine does not take
/// (continuous control, cvode, arkode, splitting, a slip) runs scalar within a batch sweep.
struct Engine {
  enum class Kind { scalar, batch };
  Kind kind = Kind::batch;
  int width = 0;  ///< lanes per batch: 0 for the widest this machine has
};
/// `--engine NAME` ("" for the default: batch where the machine has a SIMD target, else scalar) and
/// `--lanes W` (0: the widest), checked: one InputError line.
Engine parse_engine(const std::string& name, int width);
/// "scalar", or "batch (8 lanes, avx512f)".
std::string engine_name(const Engine& e);

/// Where the runner hands each finished case: `position` is its place in `indices`. Called from
/// the worker threads one call at a time (the runner serializes them), in the order the cases
/// finish; an exception from the sink fails that case.
using CaseSink = std::function<void(std::size_t position, CaseResult&& result)>;

/// Runs the given cases on `threads` threads, handing each result to `sink`. progress is called
/// from this thread with the number done, now and then. A failing case stops the run (the cases
/// running finish; no new one starts); the lowest failing index is thrown as a CaseError.
void run_cases_into(const SweepSpec& spec, const std::optional<TruthSpec>& truth, const std::vector<long long>& indices,
                    int threads, const CaseSink& sink, const std::function<void(long long done)>& progress = {},
                    const Engine& engine = {});

/// run_cases_into with every result kept, in the order of `indices`.
std::vector<CaseResult> run_cases(const SweepSpec& spec, const std::optional<TruthSpec>& truth,
                                  const std::vector<long long>& indices, int threads,
                                  const std::function<void(long long done)>& progress = {},
                                  const Engine& engine = {});

/// What holding every case's result and its CSV takes on the process that writes them: each
/// case's CaseResult, its packed numbers (gathered under MPI) and its CSV row at 24 bytes a
/// number (shortest round-trip doubles run to 17 digits and a sign, exponent and comma).
double sweep_memory_bytes(const SweepSpec& spec);
/// Refuses, before anything runs, a sweep whose results would not fit in `memory_bytes`
/// (default: this machine's physical memory), naming both and what to do.
void check_sweep_fits(const SweepSpec& spec, double memory_bytes = 0.0);

/// Checks the truth settings against every grid point before anything runs.
void check_truth(const SweepSpec& spec, const TruthSpec& truth);

/// A case as doubles and back, for gathering across MPI ranks.
void pack(const CaseResult& r, std::vector<double>& out);
CaseResult unpack(const double*& p);

}  // namespace marsatt::studies
