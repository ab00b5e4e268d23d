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
/// Percentiles of each metric per grid point.
std::string sweep_summary(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth);
}  // namespace marsatt::studies
