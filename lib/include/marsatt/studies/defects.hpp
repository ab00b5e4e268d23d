#pragma once
// marsatt validate, the local defects (issue 40): for every pair of their consecutive samples,
// the course's step (RK4 at their dt, the course's control at its period, the mode from the
// course's rule) from *their* state at the first to the time of the second, against their
// second. A slip acts where it acts: outside the modes and quantities it touches the defect is
// at roundoff, and it does not accumulate from step to step, so where and in what their code
// departs from the course can be read off their own states.
#include <optional>
#include <string>
#include <vector>

#include "marsatt/studies/scenario.hpp"
#include "marsatt/studies/trajectory.hpp"

namespace marsatt::studies {

/// One step of theirs: from their sample at t0 to their sample at t1.
struct StepDefect {
  double t0 = 0.0, t1 = 0.0;
  std::string mode;     ///< the course's mode at t0 (its rule: the mode is a function of time)
  /// their attitude at t1 relative to the course's step: the rotation vector of [B_theirs][B_course]^T,
  /// in B [rad]; its norm is attitude_difference(theirs, the course's)
  Vec3 attitude_B = Vec3::Zero();
  Vec3 rate_B = Vec3::Zero();  ///< their omega_BN_B at t1 minus the course's step's [rad/s]
  /// what their data's resolution and roundoff allow (below: the step is the course's), and
  /// whether the defect is beyond it
  double attitude_floor_rad = 0.0, rate_floor_rad_s = 0.0;
  bool attitude_beyond = false, rate_beyond = false;
  /// the attitude's own part: beyond its floor after what the rate defect makes of it over the
  /// step (a torque or inertia off by a constant a gives rate a dt and attitude a dt^2 / 2)
  bool kinematic = false;
  bool long_set = false;
  bool across_switch = false;  ///< a mode switch lies inside the step (their samples coarser than the control)  ///< their sigma at t0 is beyond |sigma| = 1 (the course steps from the short set)
  /// steps of one control period: the body torque the course holds over the step (from their
  /// state at t0), and the one that takes their rate from t0 to theirs at t1 over it (solved
  /// through the course's own step); absent for longer steps
  std::optional<Vec3> torque_course_B, torque_theirs_B;
  bool beyond() const { return attitude_beyond || rate_beyond; }
};

/// The defects of one mode interval (validate's intervals, by each step's t0).
struct DefectInterval {
  std::size_t steps = 0, beyond = 0;  ///< steps starting in it; of them, beyond their floor
  double max_attitude_rad = 0.0, median_attitude_rad = 0.0;
  double max_rate_rad_s = 0.0, median_rate_rad_s = 0.0;
};

struct LocalDefects {
  /// why there are none (their file has no rates; their samples are off the control grid); empty:
  /// computed
  std::string unavailable;
  std::vector<StepDefect> steps;
  std::vector<DefectInterval> intervals;  ///< one per validate interval
  std::optional<std::size_t> first_beyond;  ///< the first step beyond its floor (index into steps)
  /// every step's floors within twice their roundoff terms: their data resolve their steps to
  /// roundoff (17 digits), not less (8 or 9 decimals, float32, %.5g, noise)
  bool floors_at_roundoff = true;
  double max_attitude_rad = 0.0, max_rate_rad_s = 0.0;
  /// the modes their step departs in (sun, nadir, gmo, in that order): those of the steps beyond
  /// their floor that lie in one mode (a step across a switch counts only where no other is beyond)
  std::vector<std::string> modes;
  /// beyond-floor steps seen in: "" (none), "attitude", "rate", "attitude and rate"
  std::string quantity;
  /// in words: where and in what their step departs from the course's, and what of the course's
  /// problem that points at ("their step departs from the course's only in nadir and gmo modes, from
  /// 1918 s, in the rates: ...")
  std::string reading;
};

/// What the floors are made of: their data's resolution (sigma's spacing q_sigma, and each
/// sample's rate spacing q_omega, empty: exact) and roundoff.
struct DefectResolution {
  double sigma = 0.0;
  std::vector<double> rate;  ///< per sample [rad/s]
};

/// A scenario's step from their own states: at each of their samples, the state the step from
/// their previous sample reached (index 0: their first state, as the scenario holds it), the
/// torque the scenario holds from their state there, and its mode. Sampled control steps from
/// each sample to the next; control inside the steps (stagewise) too, its run recording at their
/// samples. Their state is taken in the short set where the scenario switches MRP sets (the
/// course's run never holds the long set at a control update), as it is where it does not. With a
/// segment hand-off the step to a mode switch reaches the state handed on (its lead before the
/// switch), and the run goes on from that state until their next sample.
/// InputError when their file has no rates, or a sample is off the control grid (why: the same
/// words as LocalDefects::unavailable).
struct StepRun {
  std::vector<State> from;     ///< their state at each sample, as the scenario holds it (the steps' starts)
  std::vector<State> reached;
  std::vector<Vec3> u_B;
  std::vector<std::string> mode;
};
/// windows: only the steps inside these spans of their samples, [first, last] by index (each run
/// from its first sample without the run up to it); the other entries are left empty. None: all.
using StepWindows = std::vector<std::pair<std::size_t, std::size_t>>;
StepRun step_run(const Scenario& s, const Trajectory& theirs, const StepWindows& windows = {});
/// Why their trajectory has no local defects (no rates, one sample, a sample off the control
/// grid), or empty when it has.
std::string no_steps(const Scenario& s, const Trajectory& theirs);

/// The local defects of their trajectory against the course's step. course: the scenario as RK4
/// at their dt (sampled control). interval_t0 and interval_mode: validate's mode intervals (their
/// starts, in order, and their modes), for the per-interval figures.
LocalDefects local_defects(const Scenario& course, const Trajectory& theirs, const DefectResolution& resolution,
                           const std::vector<double>& interval_t0, const std::vector<std::string>& interval_mode);

}  // namespace marsatt::studies
