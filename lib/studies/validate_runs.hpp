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
/// The attitude error: the principal angle, whichever MRP set each side holds.
std::vector<double> attitude_errors(const std::vector<Vec3>& theirs, const std::vector<State>& ours);
// The difference of two runs of one problem: the principal angle when both hold the same MRP
// set, else the distance between the two sets' vectors (~1 to 2): a run that switches at other
// times, or never, differs from one that switches at |sigma| = 1 even when the attitude agrees.
std::vector<double> differences(const std::vector<Vec3>& theirs, const std::vector<State>& ours);
/// The principal angle between two MRP attitudes.
double angle(const Vec3& a, const Vec3& b);
double max_of(const std::vector<double>& v);
/// The variants fitted to their data: fills v.variants, and v.best_variant with its residual when
/// one explains a difference RK4 at dt does not. base: the scenario as RK4 at their dt.
void diagnose(Validation& v, const Scenario& scenario, const Scenario& base, const Trajectory& theirs);

}  // namespace marsatt::studies::detail
