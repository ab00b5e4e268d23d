#pragma once
// The runs validate compares against and the differences it measures: shared by the comparison
// (validate.cpp) and the diagnosis (diagnosis.cpp); private to the studies library.
#include <vector>

#include "marsatt/simulation.hpp"
#include "marsatt/studies/validate.hpp"

namespace marsatt::studies::detail {

struct Run {
  std::vector<State> x;  // at their times
  std::vector<Mode> mode;
  std::vector<ModeSwitch> switches;
};

/// The scenario's run, its state at each of the given times.
Run run_at(const Scenario& s, const std::vector<double>& times);
/// The principal angle between two MRP attitudes, whichever set each holds.
double angle(const Vec3& a, const Vec3& b);
/// Per sample: the principal angle between their attitude and the run's.
std::vector<double> attitude_errors(const std::vector<Vec3>& theirs, const std::vector<State>& ours);
double max_of(const std::vector<double>& v);
/// The mode interval of each time (times increasing): the last of the intervals starting at or
/// before it (the first for a time before them all).
std::vector<std::size_t> interval_of_each(const std::vector<Interval>& intervals, const std::vector<double>& t);
/// The slips fitted to their data: fills v.variants, v.diagnosis, v.residual_rad, v.explained,
/// v.best_variant and v.best_residual. base: the scenario as RK4 at their dt.
void diagnose(Validation& v, const Scenario& scenario, const Scenario& base, const Trajectory& theirs);

}  // namespace marsatt::studies::detail
