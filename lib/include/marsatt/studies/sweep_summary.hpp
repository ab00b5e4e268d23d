#pragma once
// marsatt sweep, the summary: the per-case CSV and the percentiles of each metric per grid point.
#include <string>
#include <vector>

#include "marsatt/studies/sweep_runner.hpp"

namespace marsatt::studies {

/// The nearest-rank percentile p (0 < p <= 100) of the values that are not NaN: the smallest value
/// with at least p % of them at or below it (NaN when all are NaN or there are none).
double percentile(std::vector<double> values, double p);

/// The per-case CSV (results sorted by index, all of them).
std::string sweep_csv(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth);
/// The command that reproduces a sweep's output: `marsatt sweep SPEC` with the options that change
/// its bytes (the truth's, and `extra`, e.g. "--case 7"). Those that change no byte (--engine,
/// --lanes, --threads, the output paths, --quiet) are left out: any engine, width, thread or rank
/// count writes the same file.
std::string sweep_command(const SweepSpec& spec, const std::optional<TruthSpec>& truth, const std::string& extra = "");
/// The provenance every sweep output starts with, as comment lines ("# "): marsatt's version, the
/// command, the seed, and the spec's text line by line.
std::string sweep_provenance(const SweepSpec& spec, const std::optional<TruthSpec>& truth,
                             const std::string& extra = "");
/// Percentiles of each metric per grid point.
std::string sweep_summary(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth);
}  // namespace marsatt::studies
