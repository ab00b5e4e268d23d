// marsatt validate, the local defects: the course's step from their own states (see defects.hpp).
#include "marsatt/studies/defects.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>
#include <optional>
#include <set>

#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/simulation.hpp"

namespace marsatt::studies {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Roundoff of one step written by other code (another order of the same operations): the
// defects of course solutions printed with 17 digits measure 2e-16 to 6e-16 rad and 3e-17 rad/s
// (issue 40); 64 epsilon (1.4e-14) is twenty times the largest, and a thousandth of the smallest
// slip's signature measured there (7e-12 rad).
constexpr double kRoundoff = 64.0 * kEps;
// The attitude's own part of a defect (below) is read beyond what the rate defect makes of it
// when it is more than this share of the defect, the allowance for the gyroscopic coupling over a
// step (|omega| dt ~ 0.05 rad on the mission) and for an error that turns within it.
constexpr double kKinematicShare = 0.25;

// What of an attitude defect d_theta no error of the angular acceleration within the step makes,
// given the rate defect d_omega it leaves: an acceleration error a(tau) along e over the step
// gives d_omega = e int a and d_theta = e int (dt - tau) a, between 0 and dt times d_omega along
// e where a keeps its sign (a constant: dt / 2; growing from 0, a torque recomputed within the
// step: dt / 3). The part across e and the part along it outside [0, dt |d_omega|].
double own_part(const Vec3& d_theta, const Vec3& d_omega, double dt) {
  const double w = d_omega.norm();
  if (w == 0.0) return d_theta.norm();
  const Vec3 e = d_omega / w;
  const double along = d_theta.dot(e);
  return (d_theta - along * e).norm() + std::max(0.0, along - dt * w) + std::max(0.0, -along);
}

// The rotation vector of [A][B]^T (the rotation taking attitude B to A) [rad], in the B frame.
Vec3 rotation_vector(const Vec3& sigma_A, const Vec3& sigma_B) {
  const Vec3 s = dcm_to_mrp(mrp_to_dcm(sigma_A) * mrp_to_dcm(sigma_B).transpose());
  const double n = s.norm();
  return n > 0.0 ? Vec3(4.0 * std::atan(n) / n * s) : Vec3::Zero();
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

bool on_grid(double t, double tc) { return std::abs(std::round(t / tc) * tc - t) <= 1e-9 * std::max(1.0, t); }

// Which mode interval each time falls in: the last starting at or before it.
std::size_t interval_index(const std::vector<double>& t0, double t) {
  std::size_t k = 0;
  while (k + 1 < t0.size() && t >= t0[k + 1]) ++k;
  return k;
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) out += (i == 0 ? "" : i + 1 == words.size() ? " and " : ", ") + words[i];
  return out;
}

// The reading in words (see LocalDefects::reading).
std::string reading_of(const LocalDefects& d, const std::vector<std::string>& interval_mode) {
  if (!d.first_beyond)
    return "every step of theirs is the course's from their own state, to their data's resolution: what differs "
           "over the run, if anything, is where they start (the initial state) or their time column";
  std::set<std::string> modes_seen, modes_beyond(d.modes.begin(), d.modes.end());
  for (std::size_t k = 0; k < d.intervals.size(); ++k)
    if (d.intervals[k].steps > 0) modes_seen.insert(interval_mode[k]);
  bool rates = false, kinematic = false, all_long = true;
  for (const StepDefect& s : d.steps) {
    rates = rates || s.rate_beyond;
    kinematic = kinematic || s.kinematic;
    if (s.beyond()) all_long = all_long && s.long_set;
  }
  const bool every_mode = modes_beyond == modes_seen;
  std::vector<std::string> names;
  for (const char* m : {"sun", "nadir", "gmo"})
    if (modes_beyond.count(m)) names.emplace_back(m);
  const StepDefect& first = d.steps[*d.first_beyond];
  std::string where = every_mode ? (modes_seen.size() == 1 ? "in " + names[0] + " mode, the only one their run holds"
                                                            : std::string("in every mode"))
                                 : "only in " + joined(names) + " mode" + (names.size() > 1 ? "s" : "");
  const std::string from = first.t0 == 0.0 ? "from t = 0" : fmt::format("from {:g} s", first.t0);
  std::string what, cause;
  if (kinematic && !rates && all_long) {
    what = "in the attitude only, at samples of theirs beyond |sigma| = 1 (the long set) and nowhere else";
    cause = "the MRP set: the course steps from the short set";
  } else if (kinematic && !rates) {
    what = "in the attitude only";
    cause = "the kinematics (the MRP rate, the MRP set switch) or the time column";
  } else if (kinematic) {
    what = "in the rates and in the attitude beyond what those rates make of it";
    cause = every_mode ? "the dynamics and the kinematics" : "those modes' reference and the kinematics";
  } else {
    what = "in the rates (the attitude as those rates make it)";
    cause = every_mode ? "the dynamics (inertia, torque) or the control law"
                       : "the torque in " + std::string(names.size() > 1 ? "those modes" : "that mode") +
                             ": its reference (the frame or its rate) or its control";
  }
  return fmt::format("their step departs from the course's {}, {}, {}: {}", where, from, what, cause);
}

}  // namespace

std::string no_steps(const Scenario& s, const Trajectory& theirs) {
  if (theirs.omega_BN_B.empty()) return "their file has no rates: a step from their own state needs omega_BN_B";
  if (theirs.t.size() < 2) return "one sample: no step to take";
  const double tc = s.control_period_s;
  for (double t : theirs.t)
    if (!on_grid(t, tc))
      return fmt::format("their sample at {:g} s is between two control updates (every {:g} s): a step from their "
                         "state starts at one",
                         t, tc);
  return "";
}

StepRun step_run(const Scenario& s, const Trajectory& theirs, const StepWindows& windows) {
  const std::string why = no_steps(s, theirs);
  if (!why.empty()) throw InputError(why);
  const std::size_t n = theirs.t.size();
  const SimulationConfig base = s.simulation();
  StepRun out;
  out.reached.resize(n);
  out.u_B.resize(n);
  out.mode.resize(n);
  std::vector<State>& from = out.from;
  from.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    from[i] = make_state(s.switch_mrp ? mrp_short(theirs.sigma_BN[i]) : theirs.sigma_BN[i], theirs.omega_BN_B[i]);
  // The run restarts from their state at each of their samples, and the state it reached there
  // is the scenario's step from their previous one.
  const auto at = [&](std::size_t& next, double t) {
    const double eps = 1e-9 * std::max(1.0, t);
    while (next < n && theirs.t[next] < t - eps) ++next;
    return next < n && std::abs(theirs.t[next] - t) <= eps;
  };
  struct AtTheirs final : SampleSink {
    StepRun& out;
    const std::function<bool(std::size_t&, double)> at;
    std::size_t i = 0;
    // A segment hand-off (control.segment_handoff_s) starts the new mode's segment from the state
    // its lead before the switch: what the step to a switch reaches is that state, handed on, not
    // the state the integration reached there.
    bool handoff = false;
    std::optional<Mode> before;  // the mode at this run's previous control update
    AtTheirs(StepRun& o, std::function<bool(std::size_t&, double)> a, std::size_t from_i, bool h)
        : out(o), at(std::move(a)), i(from_i), handoff(h) {}
    void record(const Sample& x) override {
      const bool switched = before && *before != x.mode;
      before = x.mode;
      if (!at(i, x.t)) return;
      out.u_B[i] = x.u_B;
      out.mode[i] = std::string(mode_name(x.mode));
      if (handoff && switched) out.reached[i] = x.x;
    }
  };
  const RigidBody body(base.inertia_B);
  auto integ = make_integrator(s.integrator_config(), body);
  const StepWindows all = {{0, n - 1}};
  for (const auto& window : windows.empty() ? all : windows) {
    const std::size_t first = window.first, last = window.second;  // (a lambda below takes first)
    SimulationConfig cfg = base;
    // sampled control restarts at each control update (those on their samples); control inside
    // the steps at each recorded sample: every control period
    cfg.output_interval_s = cfg.control_period_s;
    cfg.restart_from_s = theirs.t[first];
    cfg.x0 = from[first];
    cfg.final_time_s = theirs.t[last];
    std::size_t next = first;
    cfg.restart = [&](double t, const State& x) -> const State* {
      if (!at(next, t)) return nullptr;
      // (a window's first sample is the previous window's last: what that step reached stays)
      if (next != first || first == 0) out.reached[next] = x;
      return &from[next];
    };
    AtTheirs sink(out, at, first, cfg.segment_handoff_s > 0.0);
    simulate(cfg, *integ, &sink);
  }
  return out;
}

LocalDefects local_defects(const Scenario& course, const Trajectory& theirs, const DefectResolution& resolution,
                           const std::vector<double>& interval_t0, const std::vector<std::string>& interval_mode) {
  LocalDefects d;
  d.intervals.resize(interval_t0.size());
  const std::size_t n = theirs.t.size();
  d.unavailable = no_steps(course, theirs);
  if (!d.unavailable.empty()) return d;
  const StepRun run = step_run(course, theirs);
  const std::vector<State>& reached = run.reached;
  const std::vector<Vec3>& u_course = run.u_B;
  const std::vector<std::string>& mode = run.mode;
  const SimulationConfig cfg = course.simulation();
  const double tc = cfg.control_period_s;
  const IntegratorConfig ic = course.integrator_config();
  const RigidBody body(cfg.inertia_B);
  const std::vector<State>& from = run.from;  // their torque is solved from the step's own start
  // The floors: sigma rounded by q at both ends moves the attitude by up to 4 sqrt(3) q each (as
  // validate's tolerance reads an MRP off by q in each component); the rate rounded by q_omega at
  // t0 moves it by sqrt(3) q_omega dt. The rate's: its rounding at both ends, sqrt(3) q_omega
  // each, and what the rounding at t0 does to the torque over the step (K 4 sqrt(3) q_sigma + P
  // sqrt(3) q_omega, through the largest 1/I); roundoff 64 eps, of the rates' size for the rates.
  const PdGains gains = cfg.resolved_gains();
  const double inv_I = 1.0 / Eigen::SelfAdjointEigenSolver<Mat3>(cfg.inertia_B).eigenvalues().minCoeff();
  double omega_scale = 0.0;
  for (const Vec3& w : theirs.omega_BN_B) omega_scale = std::max(omega_scale, w.norm());
  const double r3 = std::sqrt(3.0), q_s = resolution.sigma;
  auto q_w = [&](std::size_t i) { return resolution.rate.empty() ? 0.0 : resolution.rate[i]; };
  auto side = make_integrator(ic, body);
  std::vector<std::vector<double>> att(d.intervals.size()), rate(d.intervals.size());
  d.steps.reserve(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    StepDefect s;
    s.t0 = theirs.t[i];
    s.t1 = theirs.t[i + 1];
    s.mode = mode[i];
    s.long_set = theirs.sigma_BN[i].squaredNorm() > 1.0;
    const double dt = s.t1 - s.t0;
    s.attitude_B = rotation_vector(theirs.sigma_BN[i + 1], reached[i + 1].head<3>());
    s.rate_B = theirs.omega_BN_B[i + 1] - reached[i + 1].tail<3>();
    s.attitude_floor_rad = 2.0 * 4.0 * r3 * q_s + r3 * q_w(i) * dt + kRoundoff;
    s.rate_floor_rad_s = r3 * (q_w(i) + q_w(i + 1)) + dt * inv_I * (gains.K * 4.0 * r3 * q_s + gains.P * r3 * q_w(i)) +
                         kRoundoff * std::max(omega_scale, 1e-3);
    s.attitude_beyond = s.attitude_B.norm() > s.attitude_floor_rad;
    s.rate_beyond = s.rate_B.norm() > s.rate_floor_rad_s;
    d.floors_at_roundoff = d.floors_at_roundoff && s.attitude_floor_rad <= 2.0 * kRoundoff &&
                           s.rate_floor_rad_s <= 2.0 * kRoundoff * std::max(omega_scale, 1e-3);
    s.kinematic = s.attitude_beyond &&
                  (!s.rate_beyond || own_part(s.attitude_B, s.rate_B, dt) >
                                         std::max(s.attitude_floor_rad, kKinematicShare * s.attitude_B.norm()));
    if (std::abs(dt - tc) <= 1e-9 * tc) {
      // Their torque: the u that, held over the step, takes their rate at t0 to theirs at t1
      // through the course's step. omega(t1) is nearly linear in u (d omega / d u = dt I^-1 but
      // for the gyroscopic term), so Newton's iteration with that slope converges in a few.
      s.torque_course_B = u_course[i];
      Vec3 u = u_course[i];
      for (int it = 0; it < 4; ++it) {
        side->reset(s.t0, from[i]);
        side->hold_input(u);
        side->advance(s.t1);
        u += cfg.inertia_B * (theirs.omega_BN_B[i + 1] - side->state().tail<3>()) / dt;
      }
      s.torque_theirs_B = u;
    }
    const std::size_t k = interval_index(interval_t0, s.t0);
    s.across_switch = k != interval_index(interval_t0, s.t1 - 1e-9 * std::max(1.0, s.t1));
    if (k < d.intervals.size()) {
      DefectInterval& in = d.intervals[k];
      ++in.steps;
      if (s.beyond()) ++in.beyond;
      in.max_attitude_rad = std::max(in.max_attitude_rad, s.attitude_B.norm());
      in.max_rate_rad_s = std::max(in.max_rate_rad_s, s.rate_B.norm());
      att[k].push_back(s.attitude_B.norm());
      rate[k].push_back(s.rate_B.norm());
    }
    d.max_attitude_rad = std::max(d.max_attitude_rad, s.attitude_B.norm());
    d.max_rate_rad_s = std::max(d.max_rate_rad_s, s.rate_B.norm());
    if (s.beyond() && !d.first_beyond) d.first_beyond = d.steps.size();
    d.steps.push_back(s);
  }
  for (std::size_t k = 0; k < d.intervals.size(); ++k) {
    d.intervals[k].median_attitude_rad = median_of(att[k]);
    d.intervals[k].median_rate_rad_s = median_of(rate[k]);
  }
  // The modes it departs in: those of the steps beyond their floor that lie in one mode; a step
  // across a mode switch (their samples coarser than the control) tells which only when no other does.
  std::set<std::string> in_one, across;
  for (const StepDefect& s : d.steps)
    if (s.beyond()) (s.across_switch ? across : in_one).insert(s.mode);
  if (in_one.empty()) in_one = across;
  for (const char* m : {"sun", "nadir", "gmo"})
    if (in_one.count(m)) d.modes.emplace_back(m);
  bool any_att = false, any_rate = false;
  for (const StepDefect& s : d.steps) any_att = any_att || s.attitude_beyond, any_rate = any_rate || s.rate_beyond;
  d.quantity = any_att && any_rate ? "attitude and rate" : any_att ? "attitude" : any_rate ? "rate" : "";
  d.reading = reading_of(d, interval_mode);
  return d;
}

}  // namespace marsatt::studies
