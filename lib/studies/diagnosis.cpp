// marsatt validate, the diagnosis: each known slip of the course's problem run as RK4 at their
// dt with its parameter fitted (a finite-difference h and reading, a step, decimals), the best
// one kept, and the others searched on top of it while each halves what is left.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <map>
#include <numbers>

#include "marsatt/kinematics.hpp"
#include "marsatt/studies/defects.hpp"
#include "parallel.hpp"
#include "validate_runs.hpp"

namespace marsatt::studies {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A finite difference's h is searched from 1e-6 to 100 s (log10: -6 to 2), and a refit stays there
// (review R5-11: a golden search moved it by 0.3 decades a round, to 2323 s).
constexpr double kFdLog10HMin = -6.0, kFdLog10HMax = 2.0;
// The readings of a finite difference's [omega~] the search tries (the whole run's and their steps').
constexpr const char* kReadings[] = {"antisymmetric", "vee", "upper", "lower", "inertial"};

// How a slip's parameter is searched (Search::fit and refit) and printed (Slip::detail).
enum class Param {
  none,       // no parameter: the slip is on or off
  fd_h,       // a finite difference's step h [s], over eight decades, with its reading of [omega~]
  rk4_step,   // RK4's step dt [s], among the divisors of the control period
  handoff_s,  // the hand-off's lead [s]: their dt and the control period's divisors
  decimals,   // the gains' decimals
  offset_steps,   // the reference frames' offset in control steps: -2, -1, +1, +2
  written,   // a stated constant as written (SlipKind::stated): a late digit changed, dropped or added
             // (20424.29 km for 20424.2, 7.09e-5 rad/s for 7.09003e-5, I33 = 7.6 for 7.5), or, for
             // one with no last digit (K = 1/180, P = 1/6), rounded or cut short (0.00556, 0.1666)
  phase_deg,  // an orbit's theta0 moved [deg]: not searched, the alternative a rate is told from
  control_period_s,  // the control period [s]: the course's divided by 2 to 1000, RK4's step matching
                     // it where their step does not divide it
};

// A known slip: one entry. Its name (what validate prints and the tests read), the group of slips
// that cannot stand together (0: none), its parameter, and the scenario it makes from the course's.
struct SlipKind {
  const char* name;
  int group;  // 1: one finite difference of the GMO frame; 2: one set of orbit rates; 3: one timing of the control
  Param param;
  void (*apply)(Scenario& s, double parameter, const std::string& reading);
  // Param::written: the course's value of the constant, from the course's scenario, and how its
  // written value prints (symbol = value unit)
  double (*stated)(const Scenario& s) = nullptr;
  const char* symbol = "";
  const char* unit = "";
};

// The gains written: K with the course's P; P with the K the course derives from it (its damping
// requirement, K = P^2 / (zeta^2 I_min), as code that types P and derives K has it); either beside
// the other written.
void written_gain(Scenario& s, double value, bool is_K) {
  if (is_K) {
    s.P = s.P.value_or(s.simulation().resolved_gains().P);
    s.K = value;
  } else {
    s.K = s.K.value_or(value * value / (s.max_damping * s.max_damping * s.simulation().gain_report().principal_inertia.minCoeff()));
    s.P = value;
  }
}

void finite_difference(Scenario& s, const char* scheme, double h, const std::string& reading) {
  s.gmo_rate = scheme;
  s.gmo_rate_h_s = h;
  s.gmo_rate_reading = reading.empty() ? "antisymmetric" : reading;
}

// The torque updated every `period` seconds (code that recomputes it at every step of a finer
// RK4: issue 32.9), RK4 at that step unless their step divides the period.
void control_period(Scenario& s, double period) {
  const double n = std::round(period / s.dt_s);
  if (!(n >= 1.0 && std::abs(n * s.dt_s - period) <= 1e-9 * period)) s.dt_s = period;
  s.control_period_s = period;
}

// The table, in the order the search tries the slips (its ties go to the first); no-mrp-switch
// last: it is found from the MRP sets, not searched.
const std::vector<SlipKind>& slip_kinds() {
  static const std::vector<SlipKind> kinds = {
      {"mu-rates", 2, Param::none, [](Scenario& s, double, const std::string&) { s.orbit_rates = "from_mu"; }},
      {"mu-rate-lmo", 2, Param::none, [](Scenario& s, double, const std::string&) { s.orbit_rates = "from_mu_lmo"; }},
      {"mu-rate-gmo", 2, Param::none, [](Scenario& s, double, const std::string&) { s.orbit_rates = "from_mu_gmo"; }},
      {"stagewise-control", 3, Param::none, [](Scenario& s, double, const std::string&) { s.timing = "stagewise"; }},
      {"stagewise-mode-per-stage", 3, Param::none,
       [](Scenario& s, double, const std::string&) { s.timing = "stagewise", s.stage_mode = "stage"; }},
      {"control-period", 3, Param::control_period_s, [](Scenario& s, double p, const std::string&) { control_period(s, p); }},
      {"gmo-backward-fd", 1, Param::fd_h,
       [](Scenario& s, double h, const std::string& r) { finite_difference(s, "backward", h, r); }},
      {"gmo-forward-fd", 1, Param::fd_h,
       [](Scenario& s, double h, const std::string& r) { finite_difference(s, "forward", h, r); }},
      {"gmo-central-fd", 1, Param::fd_h,
       [](Scenario& s, double h, const std::string& r) { finite_difference(s, "central", h, r); }},
      {"gmo-dr-reversed", 0, Param::none, [](Scenario& s, double, const std::string&) { s.gmo_dr = "lmo_minus_gmo"; }},
      {"rate-frame", 0, Param::none, [](Scenario& s, double, const std::string&) { s.gmo_rate_map = "BRc"; }},
      {"mrp-switch-in-stages", 0, Param::none,
       [](Scenario& s, double, const std::string&) { s.switch_mrp_in_stages = true; }},
      {"gains-rounded", 0, Param::decimals, [](Scenario& s, double d, const std::string&) { s.gain_decimals = d; }},
      {"segment-handoff", 0, Param::handoff_s,
       [](Scenario& s, double h, const std::string&) { s.segment_handoff_s = h; }},
      {"mrp-subtraction", 0, Param::none, [](Scenario& s, double, const std::string&) { s.sigma_BR = "subtraction"; }},
      {"rk4-step", 0, Param::rk4_step, [](Scenario& s, double dt, const std::string&) { s.dt_s = dt; }},
      {"reference-offset", 0, Param::offset_steps,
       [](Scenario& s, double n, const std::string&) { s.reference_offset_steps = n; }},
      // the stated constants as written (each orbit's radius, rate, Omega, i and theta0; the gains;
      // the principal inertias), in the order of the spec's table. The GMO's Omega is not one: at
      // i = 0 only Omega + theta acts, so a written Omega is the written theta0 it adds to (a GMO
      // Omega of 5 deg is named gmo-theta0 = 255 deg).
      {"lmo-radius", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.lmo.radius_km = x; },
       [](const Scenario& s) { return s.lmo.radius_km; }, "r", "km"},
      {"lmo-rate", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.lmo.rate_rad_s = x; },
       [](const Scenario& s) { return s.lmo.rate_rad_s; }, "rate", "rad/s"},
      {"lmo-raan", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.lmo.raan_deg = x; },
       [](const Scenario& s) { return s.lmo.raan_deg; }, "Omega", "deg"},
      {"lmo-inclination", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.lmo.inclination_deg = x; },
       [](const Scenario& s) { return s.lmo.inclination_deg; }, "i", "deg"},
      {"lmo-theta0", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.lmo.theta0_deg = x; },
       [](const Scenario& s) { return s.lmo.theta0_deg; }, "theta0", "deg"},
      {"gmo-radius", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.gmo.radius_km = x; },
       [](const Scenario& s) { return s.gmo.radius_km; }, "r", "km"},
      {"gmo-rate", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.gmo.rate_rad_s = x; },
       [](const Scenario& s) { return s.gmo.rate_rad_s; }, "rate", "rad/s"},
      {"gmo-inclination", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.gmo.inclination_deg = x; },
       [](const Scenario& s) { return s.gmo.inclination_deg; }, "i", "deg"},
      {"gmo-theta0", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.gmo.theta0_deg = x; },
       [](const Scenario& s) { return s.gmo.theta0_deg; }, "theta0", "deg"},
      {"gain-k", 0, Param::written, [](Scenario& s, double x, const std::string&) { written_gain(s, x, true); },
       [](const Scenario& s) { return s.simulation().resolved_gains().K; }, "K", "N m"},
      {"gain-p", 0, Param::written, [](Scenario& s, double x, const std::string&) { written_gain(s, x, false); },
       [](const Scenario& s) { return s.simulation().resolved_gains().P; }, "P", "N m s"},
      {"inertia-11", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.inertia_kg_m2(0, 0) = x; },
       [](const Scenario& s) { return s.inertia_kg_m2(0, 0); }, "I11", "kg m^2"},
      {"inertia-22", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.inertia_kg_m2(1, 1) = x; },
       [](const Scenario& s) { return s.inertia_kg_m2(1, 1); }, "I22", "kg m^2"},
      {"inertia-33", 0, Param::written, [](Scenario& s, double x, const std::string&) { s.inertia_kg_m2(2, 2) = x; },
       [](const Scenario& s) { return s.inertia_kg_m2(2, 2); }, "I33", "kg m^2"},
      // (not searched: what a rate as written must be told from, over a short span of their data)
      {"lmo-phase", 0, Param::phase_deg, [](Scenario& s, double d, const std::string&) { s.lmo.theta0_deg += d; }},
      {"gmo-phase", 0, Param::phase_deg, [](Scenario& s, double d, const std::string&) { s.gmo.theta0_deg += d; }},
      {"no-mrp-switch", 0, Param::none, [](Scenario& s, double, const std::string&) { s.switch_mrp = false; }},
  };
  return kinds;
}

const SlipKind* kind_of(const std::string& name) {
  for (const SlipKind& k : slip_kinds())
    if (name == k.name) return &k;
  return nullptr;
}

const SlipKind& kind(const std::string& name) {
  const SlipKind* k = kind_of(name);
  if (k == nullptr) throw InputError(name + ": not a variant");
  return *k;
}

bool is_fd(const std::string& name) {
  const SlipKind* k = kind_of(name);
  return k != nullptr && k->param == Param::fd_h;
}

// A slip that writes a stated constant otherwise (Param::written).
bool is_written(const std::string& name) { return kind(name).param == Param::written; }

// The course's value of the constant a written slip writes otherwise.
double stated_constant(const Scenario& base, const std::string& name) { return kind(name).stated(base); }

// Slips that cannot stand together: one finite difference, one set of orbit rates.
int group_of(const std::string& name) { return kind(name).group; }

// Whether `name` cannot join these slips: it is one of them, or of one's group.
bool clashes(const std::string& name, const std::vector<Slip>& slips) {
  return std::any_of(slips.begin(), slips.end(), [&](const Slip& s) {
    return s.variant == name || (group_of(name) != 0 && group_of(name) == group_of(s.variant));
  });
}

}  // namespace

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const SlipKind& k : slip_kinds())
      if (std::string(k.name) != "no-mrp-switch" && k.param != Param::phase_deg) n.emplace_back(k.name);
    return n;
  }();
  return names;
}

std::string Slip::detail() const {
  if (!parameter) return "";
  const double p = *parameter;
  switch (kind(variant).param) {
    case Param::fd_h:
      if (roundoff) return fmt::format("h ~ {:.0e} s, roundoff", p);
      return fmt::format("h = {:.3g} s{}", p, reading.empty() || reading == "antisymmetric" ? "" : ", " + reading + " reading");
    case Param::decimals: return fmt::format("decimals = {}", p);
    case Param::written: return fmt::format("{} = {:.10g} {}", kind(variant).symbol, p, kind(variant).unit);
    case Param::phase_deg: return fmt::format("theta0 {:+.3g} deg", p);
    case Param::offset_steps: return fmt::format("{:+g} step{}", p, std::abs(p) == 1.0 ? "" : "s");
    case Param::control_period_s: return fmt::format("period = {:.6g} s", p);
    case Param::handoff_s: return fmt::format("lead = {:.6g} s", p);
    default:
      if (roundoff) return fmt::format("dt <= {:.3g} s; every finer step fits as well, below what their data resolves", p);
      return fmt::format("dt = {:.6g} s", p);
  }
}

Scenario with_variant(Scenario s, const std::string& name, double parameter, const std::string& reading) {
  kind(name).apply(s, parameter, reading);
  return s;
}

Scenario with_slips(Scenario s, const std::vector<Slip>& slips) {
  for (const Slip& x : slips) s = with_variant(std::move(s), x.variant, x.parameter.value_or(0.0), x.reading);
  return s;
}

// The values a person writes for a stated constant r0 (the course's, with d decimals: 20424.2,
// 3796.19, 250): its last digit changed (20424.0 .. 20424.9; 250 .. 259), dropped (20424, 3796.2)
// or one added (20424.20 .. 20424.29; 250.1 .. 250.9), r0 itself left out (no slip). Each with its
// decimals (issue 40.4: a fitted constant names one of these, where it must fit, never 3796.1993).
std::vector<std::pair<int, double>> written_values(double r0) {
  int d = 0;
  while (d < 15 && std::abs(std::round(r0 * std::pow(10.0, d)) - r0 * std::pow(10.0, d)) > 1e-6) ++d;
  const double q = std::pow(10.0, -d);  // the last digit's place
  std::vector<std::pair<int, double>> out;
  const auto add = [&](int decimals, double x) {
    const double p = std::pow(10.0, decimals);
    x = std::round(x * p) / p;
    if (std::abs(x - r0) > 1e-9 * std::abs(r0)) out.emplace_back(decimals, x);
  };
  if (d == 15 && r0 > 0.0) {
    // No last digit (K = 1/180, P = 1/6: no decimals write them): r0 rounded (0.00556) or cut
    // short (0.00555) to 1 to 9 significant digits.
    const int lead = static_cast<int>(std::floor(std::log10(r0)));
    for (int digits = 1; digits <= 9; ++digits) {
      const int decimals = digits - 1 - lead;
      const double p = std::pow(10.0, decimals);
      add(decimals, r0);                                    // rounded
      add(decimals, std::floor(r0 * p * (1.0 + 1e-12)) / p);  // cut short
    }
  } else {
    if (d > 0) add(d - 1, r0);                                                      // dropped
    for (int k = 0; k <= 9; ++k) add(d, std::floor(r0 / (10.0 * q) + 1e-9) * 10.0 * q + k * q);  // changed
    for (int k = 1; k <= 9; ++k) add(d + 1, r0 + k * q / 10.0);                      // added
  }
  // one of each value (the dropped digit's is a changed one's too: 7.09e-5 and 7.09000e-5), with
  // its fewest decimals
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<int, double>> once;
  for (const auto& x : out)
    if (std::none_of(once.begin(), once.end(), [&](const auto& y) { return std::abs(y.second - x.second) <= 1e-12 * std::abs(r0); }))
      once.push_back(x);
  return once;
}

namespace detail {

namespace {

// A fit's two measures: the largest attitude difference (what is reported, and what decides
// whether a slip is kept) and the root-mean-square one (what parameters are fitted by: every
// sample counts, so one slip's parameter is not bent to offset another slip's worst sample).
struct Score {
  double max = kInf, rms = kInf;
  std::vector<double> by_interval;  // the largest in each mode interval (infinite: cannot run)
};

// A parameter near a round number is usually that number (h = 0.1 s, not 0.10004 s): the
// fitted value rounded to 1, 2 and 3 significant digits is tried as well.
std::vector<double> round_values(double x) {
  std::vector<double> out;
  if (!(x > 0.0) || !std::isfinite(x)) return out;
  const double e = std::floor(std::log10(x));
  for (int digits = 1; digits <= 3; ++digits) {
    const double q = std::pow(10.0, e - digits + 1);
    out.push_back(std::round(x / q) * q);
  }
  return out;
}

// The written values nearest x (at most n), nearest first.
std::vector<std::pair<int, double>> nearest_written(double r0, double x, std::size_t n) {
  std::vector<std::pair<int, double>> w = written_values(r0);
  std::sort(w.begin(), w.end(), [x](const auto& a, const auto& b) { return std::abs(a.second - x) < std::abs(b.second - x); });
  if (w.size() > n) w.resize(n);
  return w;
}

// The root-mean-square of the differences (0 for none).
double rms(const std::vector<double>& d) {
  double sq = 0.0;
  for (double x : d) sq += x * x;
  return std::sqrt(sq / static_cast<double>(std::max<std::size_t>(d.size(), 1)));
}

// The slips but the k-th.
std::vector<Slip> without(std::vector<Slip> slips, std::size_t k) {
  slips.erase(slips.begin() + static_cast<long>(k));
  return slips;
}

struct Search {
  const Validation& v;
  const Scenario& scenario;
  const Scenario& base;
  const Trajectory& theirs;
  /// The one-step form (issue 40): a slip is scored by the local defects their own states leave
  /// against the scenario's step with it, each over its floor (v.defects), not by the whole run's
  /// attitude difference. A score is then that ratio (at most 1: every step at its floor), and
  /// the tolerance 1.
  bool on_defects = false;
  double tol() const { return on_defects ? 1.0 : v.tolerance_rad; }
  /// on_defects: the steps the search scores (spans of their samples; empty: every step). A slip
  /// acts over a mode interval smoothly, so the first, middle and last steps of each interval
  /// tell much of it for a tenth of the runs: the greedy search takes them (on every step only
  /// where a set found on them fails there), and what is named is checked on every step.
  StepWindows windows;
  /// on_defects: the windows at the middle of each interval (a short interval's whole), away from
  /// the mode switches, where a written constant's signature is taken (fit_written)
  StepWindows middles;
  /// on_defects: a written constant tried at every written value (the greedy search's first round)
  bool scan_written = false;
  bool scored(std::size_t i) const {  // the step from sample i is in a window
    if (windows.empty()) return true;
    for (const auto& [a, b] : windows)
      if (i >= a && i < b) return true;
    return false;
  }

  // Per step (from sample i to i + 1): the larger of its attitude and rate defects against the
  // scenario with these slips, each over its floor. First m samples only when m is given.
  std::vector<double> step_ratios(const std::vector<Slip>& slips, std::size_t m = 0) const {
    Scenario s = with_slips(base, slips);
    const Trajectory* t = &theirs;
    Trajectory prefix;
    if (m > 0 && m < theirs.t.size()) {
      prefix.t.assign(theirs.t.begin(), theirs.t.begin() + static_cast<long>(m));
      prefix.sigma_BN.assign(theirs.sigma_BN.begin(), theirs.sigma_BN.begin() + static_cast<long>(m));
      prefix.omega_BN_B.assign(theirs.omega_BN_B.begin(), theirs.omega_BN_B.begin() + static_cast<long>(m));
      t = &prefix;
    }
    const StepRun r = step_run(s, *t, m > 0 ? StepWindows{} : windows);
    std::vector<double> out(t->t.size() - 1, 0.0);
    for (std::size_t i = 0; i + 1 < t->t.size(); ++i) {
      if (m == 0 && !scored(i)) continue;
      const StepDefect& f = v.defects.steps[i];
      const double att = attitude_difference(t->sigma_BN[i + 1], r.reached[i + 1].head<3>());
      const double rate = (t->omega_BN_B[i + 1] - r.reached[i + 1].tail<3>()).norm();
      out[i] = std::max(att / f.attitude_floor_rad, rate / f.rate_floor_rad_s);
    }
    return out;
  }

  std::vector<double> by_interval(const std::vector<double>& d) const {
    std::vector<double> m(v.intervals.size(), 0.0);
    for (std::size_t i = 0; i < d.size(); ++i) m[interval[i]] = std::max(m[interval[i]], d[i]);
    return m;
  }
  // the mode interval of each of their samples (v.intervals, from the truth's timeline)
  const std::vector<std::size_t> interval = interval_of_each(v.intervals, theirs.t);

  // Their data against RK4 at dt with these slips (on_defects: their steps, each over its floor,
  // in the interval of its start).
  Score score(const std::vector<Slip>& slips) const {
    try {
      if (on_defects) {
        std::vector<double> d = step_ratios(slips);
        const double worst = max_of(d), r = rms(d);
        d.push_back(0.0);  // (the last sample starts no step)
        return {worst, r, by_interval(d)};
      }
      const std::vector<double> d = attitude_errors(theirs.sigma_BN, run_at(with_slips(base, slips), theirs.t).x);
      return {max_of(d), rms(d), by_interval(d)};
    } catch (const std::exception&) {  // a combination that cannot run explains nothing
      return {kInf, kInf, std::vector<double>(v.intervals.size(), kInf)};
    }
  }

  // The intervals a score leaves beyond the tolerance (and holding samples).
  std::vector<std::size_t> beyond(const std::vector<double>& by) const {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < by.size(); ++k)
      if (v.intervals[k].samples > 0 && !(by[k] <= tol())) out.push_back(k);
    return out;
  }

  // The best fit so far of one slip on top of others, by rms.
  struct Best {
    const Search& search;
    const std::vector<Slip>& others;
    Variant out;
    double rms = kInf;
    double consider(const Slip& s) {
      std::vector<Slip> all = others;
      all.push_back(s);
      const Score sc = search.score(all);
      if (sc.rms < rms) rms = sc.rms, out.max_error_rad = sc.max, out.fit = s, out.interval_max_rad = sc.by_interval;
      return sc.rms;
    }
    void consider_round(const Slip& s) {  // s's parameter rounded to 1, 2, 3 digits
      for (double x : round_values(s.parameter.value_or(0.0))) {
        Slip r = s;
        r.parameter = x;
        consider(r);
      }
    }
  };

  // Fits `name` on top of `others`, its parameter searched in full: a finite difference's h over
  // eight decades (read by the antisymmetric part), a step, a hand-off, decimals.
  Variant fit(const std::string& name, const std::vector<Slip>& others) const {
    Best best{*this, others, Variant{name, kInf, Slip{name, std::nullopt, "", false}, {}}};
    const Param param = kind(name).param;
    if (param == Param::fd_h) {
      auto at = [&](double x) { return best.consider(Slip{name, std::pow(10.0, x), "", false}); };
      // h from 1e-6 to 100 s by decades, then golden-section on log10 h within a decade of the best
      double best_x = kFdLog10HMin, best_r = at(kFdLog10HMin);
      for (double x = kFdLog10HMin + 1.0; x <= kFdLog10HMax + 1e-9; x += 1.0) {
        const double r = at(x);
        if (r < best_r) best_r = r, best_x = x;
      }
      golden(at, std::max(kFdLog10HMin, best_x - 1.0), std::min(kFdLog10HMax, best_x + 1.0), 14);
      best.consider_round(best.out.fit);
    } else if (param == Param::rk4_step) {
      // RK4's error goes as dt^4: their error against the truth points at the step, where RK4's
      // own truncation error is largest (there it outweighs the other slips most).
      std::size_t at = 0;
      for (std::size_t i = 0; i < v.truncation.size(); ++i)
        if (v.truncation[i] > v.truncation[at]) at = i;
      const double err = v.truncation.empty() ? v.max_attitude_error_rad : v.attitude_error[at];
      const double guess = v.dt_s * std::pow(std::max(err, 1e-300) / std::max(v.truncation_error_rad, 1e-300), 0.25);
      walk_steps(best, std::lround(std::clamp(scenario.control_period_s / guess, 1.0, 1000.0)), scenario.control_period_s);
      // On top of another control period (control-period found) no divisor of the course's need
      // divide it, and their error against the truth is the hold's: the divisors of theirs, from
      // half of it (a period of 0.2 s over RK4 at 0.1 s: issue 32.9, the step found with the period)
      const double tc_theirs = with_slips(base, others).control_period_s;
      if (!(best.rms < kInf) && tc_theirs != scenario.control_period_s) walk_steps(best, 2, tc_theirs);
      below_roundoff(best);
    } else if (param == Param::handoff_s) {
      // one RK4 step early: their dt and the divisors of the control period down to a twentieth
      // (0.1 s: issue 32.7, where their dt read from the samples is 1 s)
      const double tc = scenario.control_period_s;
      std::vector<double> hs = {v.dt_s};
      for (int n = 1; n <= 20; ++n) hs.push_back(tc / n);
      std::sort(hs.begin(), hs.end());
      hs.erase(std::unique(hs.begin(), hs.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * b; }), hs.end());
      for (double h : hs) best.consider(Slip{name, h, "", false});
    } else if (param == Param::offset_steps) {
      // the 1-based-index mistake and its like: one or two control steps either way
      for (double n : {-2.0, -1.0, 1.0, 2.0}) best.consider(Slip{name, n, "", false});
    } else if (param == Param::written) {  // a stated constant written otherwise
      fit_written(best, name, stated_constant(base, name));
    } else if (param == Param::control_period_s) {
      fit_period(best, name, 0);
    } else if (param == Param::decimals) {
      // every count of decimals `run` accepts (control.gain_decimals up to 15; so few that K rounds
      // to 0 cannot run, which the score takes as explaining nothing): at 9 and 10 the rounding
      // still moves sigma by about 1e-8 rad, which a search of 1..8 missed (review R4-08)
      for (int d = 1; d <= 15; ++d) best.consider(Slip{name, static_cast<double>(d), "", false});
    } else {
      best.consider(Slip{name, std::nullopt, "", false});
    }
    return best.out;
  }

  // Refits a found slip near its parameter, the others fixed (cheaper than fit).
  Variant refit(const Slip& slip, const std::vector<Slip>& others, int iterations = 14) const {
    Best best{*this, others, Variant{slip.variant, kInf, slip, {}}};
    best.consider(slip);
    if (!slip.parameter || best.rms == 0.0) return best.out;  // (their data to the bit: nothing to refit)
    const double p = *slip.parameter;
    const Param param = kind(slip.variant).param;
    if (param == Param::fd_h) {
      golden([&](double x) { return best.consider(Slip{slip.variant, std::pow(10.0, x), slip.reading, false}); },
             std::max(kFdLog10HMin, std::log10(p) - 0.3), std::min(kFdLog10HMax, std::log10(p) + 0.3), iterations);
      best.consider_round(best.out.fit);
    } else if (param == Param::rk4_step) {
      const double tc_theirs = with_slips(base, others).control_period_s;
      walk_steps(best, std::lround(tc_theirs / p), tc_theirs);
    } else if (param == Param::control_period_s) {
      fit_period(best, slip.variant, std::lround(scenario.control_period_s / p));
    } else if (param == Param::decimals) {
      for (double d : {p - 1.0, p + 1.0})
        if (d >= 1.0 && d <= 15.0) best.consider(Slip{slip.variant, d, "", false});
    } else if (param == Param::written) {  // (the value as found stays a candidate)
      fit_written(best, slip.variant, stated_constant(base, slip.variant));
    } else {
      return fit(slip.variant, others);
    }
    return best.out;
  }

  // Their data against the scenario with these slips, as numbers a slip's signature is fitted to:
  // on their steps each step's six defects over their floors (step_residuals), over the whole run
  // each sample's attitude difference as a rotation vector (4 sigma of their [BN] [BN]^T ours).
  std::vector<double> residuals(const std::vector<Slip>& slips) const {
    if (on_defects) return step_residuals(slips);
    const Run r = run_at(with_slips(base, slips), theirs.t);
    std::vector<double> out;
    out.reserve(3 * r.x.size());
    for (std::size_t i = 0; i < r.x.size(); ++i) {
      const Vec3 d = 4.0 * dcm_to_mrp(mrp_to_dcm(theirs.sigma_BN[i]) * mrp_to_dcm(r.x[i].head<3>()).transpose());
      for (int c = 0; c < 3; ++c) out.push_back(d[c]);
    }
    return out;
  }

  // A stated constant r0 written otherwise: what is named is one of its written values
  // (written_values: their code has 20424.29, not 20424.2897, and no code has 3796.1993). In the
  // greedy search's first round on their steps each is tried (below). Otherwise the constant is
  // fitted on its signature, its effect on what is left (the run's differences, or the defects of
  // the steps at the middle windows) being smooth in it and nearly linear over the few last
  // digits a slip changes: x is the least-squares solution of the signature linearised at r0 (two
  // evaluations: r0 and r0 + h, h = 1e-6 of it), taken on by secant steps (one evaluation each, at
  // most four, while x moves by more than 1e-3 of its distance from r0: a written angle off by a
  // degree, or an inertia 5 -> 6, bends the signature), and the best of the three written values
  // nearest x is named. At most nine runs, where a search over decades took 25.
  void fit_written(Best& best, const std::string& name, double r0) const {
    // On their steps in the greedy search's first round, every written value (some 20, each a run
    // over the windows): a constant that moves a mode switch (the LMO's theta0, the GMO's phase by
    // 5 deg) leaves the steps into it in another mode until it is at its written value, defects
    // no smooth fit follows. After it, the signature is taken at the middle windows, away from
    // the switches (a switch moved that far is a slip the first round has found).
    if (on_defects && scan_written) {
      for (const auto& [decimals, w] : written_values(r0)) best.consider(Slip{name, w, "", false});
      return;
    }
    Search middle = *this;
    if (on_defects && !middles.empty()) middle.windows = middles;
    const auto with = [&](double x) {
      std::vector<Slip> all = best.others;
      all.push_back(Slip{name, x, "", false});
      return middle.residuals(all);
    };
    // from residuals a at x, the least-squares step -(J . a) / (J . J) of the signature
    // J = (b - a) / d, b the residuals at x + d (0: the constant does not act)
    const auto step = [](const std::vector<double>& a, const std::vector<double>& b, double d) {
      double ja = 0.0, jj = 0.0;
      for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
        const double j = (b[i] - a[i]) / d;
        ja += j * a[i], jj += j * j;
      }
      const double x = jj > 0.0 ? -ja / jj : 0.0;
      return std::isfinite(x) ? x : 0.0;
    };
    double x = r0;
    try {
      const double h = 1e-6 * (r0 != 0.0 ? std::abs(r0) : 1.0);
      double x_prev = r0;
      std::vector<double> r_prev = with(r0);
      x = r0 + step(r_prev, with(r0 + h), h);
      for (int it = 0; it < 4 && x != x_prev; ++it) {
        std::vector<double> r = with(x);
        const double next = x + step(r, r_prev, x_prev - x);
        const bool settled = std::abs(next - x) <= 1e-3 * std::abs(x - r0);
        x_prev = x, r_prev = std::move(r), x = next;
        if (settled) break;
      }
    } catch (const std::exception&) {  // (a value their code cannot run: the written ones nearest the last x decide)
    }
    for (const auto& [decimals, w] : nearest_written(r0, x, 3)) best.consider(Slip{name, w, "", false});
  }

  // The rms difference of their first m samples from RK4 with these slips, run to the last of them.
  double prefix_rms(const std::vector<Slip>& slips, std::size_t m) const {
    try {
      if (on_defects) return rms(step_ratios(slips, m));
      Scenario s = with_slips(base, slips);
      s.final_time_s = theirs.t[m - 1];
      const std::vector<double> t(theirs.t.begin(), theirs.t.begin() + static_cast<long>(m));
      const std::vector<Vec3> sigma(theirs.sigma_BN.begin(), theirs.sigma_BN.begin() + static_cast<long>(m));
      return rms(attitude_errors(sigma, run_at(s, t).x));
    } catch (const std::exception&) {
      return kInf;
    }
  }

  // The control period T = tc / n, n from 2 to 1000 (every divisor of the course's 1 s down to
  // 1 ms). The mode switches fall on the control grid, so past the first one the fit jumps with n;
  // before it the hold's effect goes smoothly as T. So n is searched on their samples of the first
  // mode interval (at most 100 s: the detumbling, where the hold acts most; at 1 ms, 1e5 steps a
  // try): a golden-section search on log n (16 steps: n to 0.4 %), n rounded, then a walk to the
  // neighbours while that fit improves; from n0 > 0 (a refit), the walk alone. The best is scored
  // on all their samples, unless continuous control fits those first samples at least as well.
  void fit_period(Best& best, const std::string& name, long n0) const {
    const double tc = scenario.control_period_s;
    std::size_t m = 0;
    const double until = std::min(v.intervals.size() > 1 ? v.intervals[1].t0 : kInf, theirs.t.front() + 100.0);
    while (m < theirs.t.size() && theirs.t[m] <= until) ++m;
    if (m < 2) m = theirs.t.size();
    std::map<long, double> seen;
    auto slip = [&](long n) { return Slip{name, tc / static_cast<double>(n), "", false}; };
    auto r_of = [&](long n) {
      n = std::clamp(n, 2L, 1000L);
      const auto it = seen.find(n);
      if (it != seen.end()) return it->second;
      std::vector<Slip> all = best.others;
      all.push_back(slip(n));
      return seen[n] = prefix_rms(all, m);
    };
    auto best_seen = [&] {
      return std::min_element(seen.begin(), seen.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    };
    if (n0 <= 0) {
      golden([&](double x) { return r_of(std::lround(std::exp(x))); }, std::log(2.0), std::log(1000.0), 16);
      n0 = best_seen()->first;
    }
    for (int dir : {-1, 1}) {
      long n = n0;
      while (n + dir >= 2 && n + dir <= 1000 && r_of(n + dir) < r_of(n)) n += dir;
    }
    const auto at = best_seen();
    // A period that fits their first samples no better than the torque recomputed at every stage
    // (the limit T -> 0) is no period of theirs: their control is continuous, and the run over all
    // their samples (4e6 steps at 1 ms, a second) is spared. It then explains nothing (null in
    // the JSON: no fit).
    std::vector<Slip> limit = best.others;
    limit.push_back(Slip{"stagewise-control", std::nullopt, "", false});
    if (!(at->second < prefix_rms(limit, m))) {
      best.out.fit = slip(at->first);
      best.out.no_fit = "no period fits better than control at every stage";
      return;
    }
    best.consider(slip(at->first));
  }

  // Golden-section search of f on [a, b], `iterations` times.
  template <class F>
  static void golden(const F& f, double a, double b, int iterations) {
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    double c = b - phi * (b - a), d = a + phi * (b - a);
    double rc = f(c), rd = f(d);
    for (int it = 0; it < iterations; ++it) {
      if (rc < rd) b = d, d = c, rd = rc, c = b - phi * (b - a), rc = f(c);
      else a = c, c = d, rc = rd, d = a + phi * (b - a), rd = f(d);
    }
  }

  // Every RK4 step that divides the control period tc is a candidate: from n0 steps per period,
  // walk while the fit improves (a true 0.1 s comes out 0.1 s).
  void walk_steps(Best& best, long n0, double tc) const {
    std::map<long, double> seen;
    auto r_of = [&](long n) {
      const auto it = seen.find(n);
      if (it != seen.end()) return it->second;
      const double dt = tc / static_cast<double>(n);
      double r = kInf;
      if (n >= 1 && n <= 1000 && std::abs(dt - v.dt_s) > 1e-12 * v.dt_s)  // their dt is no variant
        r = best.consider(Slip{"rk4-step", dt, "", false});
      return seen[n] = r;
    };
    for (long n : {n0 - 1, n0, n0 + 1}) r_of(n);
    for (int dir : {-1, 1}) {
      long n = n0 + dir;
      while (n + dir >= 1 && n + dir <= 1000 && r_of(n + dir) < r_of(n)) n += dir;
    }
  }

  // A step whose truncation is below their tolerance (review R4-09): every finer step fits as
  // well, and the walk stops wherever the noise puts it. Then the step is known only if one
  // divisor of the control period reproduces their first sample after the start to the digit they
  // print (marsatt's own run, or code with its arithmetic, printed in full): that one is the step.
  // Otherwise it is reported as a bound, the coarsest step that still fits (named for roundoff).
  void below_roundoff(Best& best) const {
    if (on_defects || !best.out.fit.parameter || !(best.out.max_error_rad <= v.tolerance_rad) ||
        !(v.truncation_error_rad > 0.0))
      return;
    const double tc = scenario.control_period_s;
    // RK4's error goes as dt^4: the coarsest step whose truncation is within the tolerance
    const double fits = v.dt_s * std::pow(v.tolerance_rad / v.truncation_error_rad, 0.25);
    const long n_lo = std::max(1L, static_cast<long>(std::ceil(tc / fits - 1e-9)));
    const long n_best = std::lround(tc / *best.out.fit.parameter);
    if (n_best <= n_lo) return;  // RK4's truncation tells this step from the next coarser one
    std::size_t first = 1;       // their first sample a control period or more after the start
    while (first < theirs.t.size() && theirs.t[first] < theirs.t[0] + tc - 1e-9) ++first;
    if (first >= theirs.t.size()) return;
    // 500 000 steps to the first sample for the 1000 divisors of 1 s: a tenth of a second
    const double span = theirs.t[first];
    std::vector<long> exact;
    if (span > 0.0 && span / tc * 0.5 * (1000.0 * 1001.0) <= 5e6) {
      Scenario to_first = base;
      to_first.final_time_s = theirs.t[first];
      const std::vector<double> at = {theirs.t[first]};
      for (long n = n_lo; n <= 1000; ++n) {
        std::vector<Slip> slips = best.others;
        slips.push_back(Slip{"rk4-step", tc / static_cast<double>(n), "", false});
        try {
          const Vec3 sigma = run_at(with_slips(to_first, slips), at).x.front().head<3>();
          if ((sigma - theirs.sigma_BN[first]).cwiseAbs().maxCoeff() <= 0.5 * theirs.quantum) exact.push_back(n);
        } catch (const std::exception&) {
        }
      }
    }
    if (exact.size() == 1) {
      best.consider(Slip{"rk4-step", tc / static_cast<double>(exact.front()), "", false});
      if (best.out.fit.parameter == tc / static_cast<double>(exact.front())) return;
    }
    // no one step: the coarsest that fits, as a bound (what it leaves: that step's run)
    const Slip bound{"rk4-step", tc / static_cast<double>(n_lo), "", true};
    best.rms = kInf;
    best.consider(bound);
    best.out.fit = bound;
  }

  // Per step, its attitude defect (the rotation vector) and rate defect against the scenario with
  // these slips, each over its floor: six numbers a step (on_defects).
  std::vector<double> step_residuals(const std::vector<Slip>& slips) const {
    const StepRun r = step_run(with_slips(base, slips), theirs, windows);
    std::vector<double> out;
    out.reserve(6 * theirs.t.size());
    for (std::size_t i = 0; i + 1 < theirs.t.size(); ++i) {
      if (!scored(i)) continue;
      const StepDefect& f = v.defects.steps[i];
      const Vec3 sigma = dcm_to_mrp(mrp_to_dcm(theirs.sigma_BN[i + 1]) * mrp_to_dcm(r.reached[i + 1].head<3>()).transpose());
      const Vec3 att = 4.0 * sigma / f.attitude_floor_rad;  // 4 sigma: the rotation vector, to first order
      const Vec3 rate = (theirs.omega_BN_B[i + 1] - r.reached[i + 1].tail<3>()) / f.rate_floor_rad_s;
      for (int c = 0; c < 3; ++c) out.push_back(att[c]);
      for (int c = 0; c < 3; ++c) out.push_back(rate[c]);
    }
    return out;
  }

  // The continuous parameters of the found slips (a finite difference's h, a constant as
  // written) refitted together on their steps by Gauss-Newton (on_defects): a step's defect is
  // smooth in each and does not accumulate from step to step, so the joint problem is nearly
  // linear and its parameters, which act together on the same steps, separate. Then each is taken
  // to the written value nearest it (h to 1 to 4 significant digits, a constant to the three
  // written values nearest it: their code has 1 s and 20424.29 km, not 1.0003 s), the combination
  // with the fewest digits that leaves every step at its floor; none does: h stays as fitted, a
  // constant at its nearest written value.
  void refine_jointly(std::vector<Slip>& found) const {
    std::vector<std::size_t> which;
    for (std::size_t k = 0; k < found.size(); ++k) {
      if (!found[k].parameter || found[k].roundoff) continue;
      if (kind(found[k].variant).param == Param::fd_h || is_written(found[k].variant)) which.push_back(k);
    }
    if (which.empty()) return;
    const auto is_h = [&](std::size_t k) { return kind(found[k].variant).param == Param::fd_h; };
    // x: log10 h, or r in km
    const auto get = [&](const std::vector<Slip>& f, std::size_t k) { return is_h(k) ? std::log10(*f[k].parameter) : *f[k].parameter; };
    // (h kept in its documented range: an h beyond it is no finite difference of theirs)
    const auto set = [&](std::vector<Slip>& f, std::size_t k, double x) {
      f[k].parameter = is_h(k) ? std::pow(10.0, std::clamp(x, kFdLog10HMin, kFdLog10HMax)) : x;
    };
    const auto sq = [](const std::vector<double>& r) {
      double s2 = 0.0;
      for (double x : r) s2 += x * x;
      return s2;
    };
    const std::size_t p = which.size();
    std::vector<double> r0;
    try {
      r0 = step_residuals(found);
    } catch (const std::exception&) {
      return;
    }
    double s0 = sq(r0);
    for (int it = 0; it < 8 && s0 > 0.0; ++it) {
      Eigen::MatrixXd J(r0.size(), p);
      for (std::size_t a = 0; a < p; ++a) {
        std::vector<Slip> f = found;
        const double x = get(f, which[a]), dx = is_h(which[a]) ? 1e-4 : 1e-4 * std::abs(x);
        set(f, which[a], x + dx);
        std::vector<double> r1;
        try {
          r1 = step_residuals(f);
        } catch (const std::exception&) {
          return;
        }
        for (std::size_t i = 0; i < r0.size(); ++i) J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(a)) = (r1[i] - r0[i]) / dx;
      }
      const Eigen::Map<const Eigen::VectorXd> r(r0.data(), static_cast<Eigen::Index>(r0.size()));
      const Eigen::VectorXd step = J.colPivHouseholderQr().solve(-r);
      // the step taken whole, else halved while it does not lower the sum of squares
      bool better = false;
      for (double scale = 1.0; scale > 1e-3 && !better; scale *= 0.5) {
        std::vector<Slip> f = found;
        for (std::size_t a = 0; a < p; ++a) set(f, which[a], get(f, which[a]) + scale * step[static_cast<Eigen::Index>(a)]);
        try {
          std::vector<double> r1 = step_residuals(f);
          const double s1 = sq(r1);
          if (s1 < s0) better = true, found = f, r0 = std::move(r1), s0 = s1;
        } catch (const std::exception&) {
        }
      }
      if (!better) break;
    }
    // the written values: every combination of each parameter rounded, fewest digits first
    std::vector<std::vector<std::pair<int, double>>> options(p);  // (digits, value)
    for (std::size_t a = 0; a < p; ++a) {
      const double x = *found[which[a]].parameter;
      if (is_h(which[a])) {
        const double e = std::floor(std::log10(x));
        for (int d = 1; d <= 4; ++d) {
          const double q = std::pow(10.0, e - d + 1);
          options[a].emplace_back(d, std::round(x / q) * q);
        }
      } else {  // the written values nearest it (written_values)
        options[a] = nearest_written(stated_constant(base, found[which[a]].variant), x, 3);
      }
    }
    std::vector<std::pair<int, std::vector<double>>> combos = {{0, {}}};
    for (std::size_t a = 0; a < p; ++a) {
      std::vector<std::pair<int, std::vector<double>>> next;
      for (const auto& [digits, values] : combos)
        for (const auto& [d, x] : options[a]) {
          std::vector<double> vs = values;
          vs.push_back(x);
          next.emplace_back(digits + d, vs);
        }
      combos = std::move(next);
    }
    std::stable_sort(combos.begin(), combos.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [digits, values] : combos) {
      std::vector<Slip> f = found;
      for (std::size_t a = 0; a < p; ++a) f[which[a]].parameter = values[a];
      if (score(f).max <= 1.0) {
        found = f;
        return;
      }
    }
    // None fits: h stays as fitted, but a constant names a written value only (its nearest), so
    // that a rate fitted to what the mu-rates make (7.08997927e-5) is not named as one
    for (std::size_t a = 0; a < p; ++a)
      if (!is_h(which[a]) && !options[a].empty()) found[which[a]].parameter = options[a].front().second;
  }

  // Refits every found slip with a parameter, the others fixed, one pass; a finite difference
  // with each reading of [omega~].
  void refit_together(std::vector<Slip>& found) const {
    for (std::size_t k = 0; k < found.size(); ++k) {
      if (!found[k].parameter || found[k].roundoff) continue;
      if (is_fd(found[k].variant)) {
        refit_reading(found, k);
        continue;
      }
      found[k] = refit(found[k], without(found, k)).fit;
    }
  }

  // The reading of a found finite difference's [omega~]: each refitted, the best kept.
  void refit_reading(std::vector<Slip>& found, std::size_t k) const {
    const std::vector<Slip> others = without(found, k);
    std::vector<std::future<Variant>> jobs;  // the five readings side by side
    for (const char* reading : kReadings) {
      Slip s = found[k];
      s.reading = reading;
      jobs.push_back(side_by_side([this, s, &others] { return refit(s, others); }));
    }
    Variant pick = jobs.front().get();
    for (std::size_t j = 1; j < jobs.size(); ++j) {
      const Variant r = jobs[j].get();
      if (r.max_error_rad < pick.max_error_rad) pick = r;
    }
    found[k] = pick.fit;
  }
};

// The slips searched on top of those found, while each cuts what is left (search.tol(): the
// tolerance, or each step's floor on the defects): fills found and now; first_round gets each
// slip alone (on those found before).
void add_slips(const Search& search, std::vector<Slip>& found, Score& now, std::vector<Variant>* first_round) {
  const Validation& v = search.v;
  const double tol = search.tol();
  double left = now.max;
  for (int round = 0; round < 5 && left > tol; ++round) {
    // Each slip not yet found, on top of those found, on its own thread (pure runs); in the first
    // round a written constant at each of its written values (fit_written).
    Search first = search;
    first.scan_written = round == 0;
    std::vector<std::future<Variant>> jobs;
    for (const std::string& name : variant_names()) {
      if (clashes(name, found)) continue;
      jobs.push_back(side_by_side([&first, &found, name] { return first.fit(name, found); }));
    }
    std::vector<Variant> scores;
    for (auto& j : jobs) scores.push_back(j.get());
    if (round == 0 && first_round != nullptr) *first_round = scores;
    if (scores.empty()) break;
    Variant best = *std::min_element(scores.begin(), scores.end(),
                                     [](const Variant& a, const Variant& b) { return a.max_error_rad < b.max_error_rad; });
    // A slip is kept when it cuts what is left by a tenth or more, or (issue 32.6: one slip hides
    // another, which holds the maximum elsewhere) when it explains mode intervals on its own: it
    // brings the most intervals from beyond the tolerance to within it, and no interval's
    // difference grows by more than a tenth. Whether each is needed is checked at the end.
    const Variant* keep = best.max_error_rad <= 0.9 * left ? &best : nullptr;
    // On their steps (each its own observation), by the root-mean-square as well: a slip may cut
    // the defects of most steps by far and the largest one's little (issue 40.3).
    if (keep == nullptr && search.on_defects) {
      double best_rms = now.rms;
      for (const Variant& c : scores) {
        std::vector<Slip> with = found;
        with.push_back(c.fit);
        const double r = std::isfinite(c.max_error_rad) ? search.score(with).rms : kInf;
        if (r <= 0.9 * best_rms) best_rms = r, best = c, keep = &best;
      }
    }
    if (keep == nullptr) {
      std::size_t most = 0;
      for (const Variant& c : scores) {
        if (c.interval_max_rad.size() != now.by_interval.size()) continue;
        std::size_t explains = 0;
        bool grows = false;
        for (std::size_t k = 0; k < now.by_interval.size(); ++k) {
          if (v.intervals[k].samples == 0) continue;
          explains += now.by_interval[k] > tol && c.interval_max_rad[k] <= tol;
          grows = grows || !(c.interval_max_rad[k] <= 1.1 * std::max(now.by_interval[k], tol));
        }
        // (and never one that raises the largest difference, beyond a thousandth of it: review
        // R5-11, 2.12e-6 -> 2.17e-6; where another difference holds the largest, a slip that explains
        // intervals moves it by far less, 1e-8 of it in the hidden-slip test)
        if (!grows && explains > most && c.max_error_rad <= (1.0 + 1e-3) * left) most = explains, keep = &c;
      }
    }
    if (keep == nullptr) break;
    found.push_back(keep->fit);
    // The parameters refitted together: each slip's with the others fixed, a finite
    // difference's with its reading of [omega~] (one fitted while another slip was unknown
    // has taken up some of its effect).
    search.refit_together(found);
    now = search.score(found);
    left = now.max;
  }
}

// The slips from the local defects (issue 40): each slip's one-step signature, its parameters
// fitted on their steps with every other slip found, jointly. Named only when together they
// bring every step to its floor; then returned (else nothing: the whole run decides). Each must
// be needed: without it, some step is beyond its floor again.
// The greedy search on their steps from `found`, then the joint refit: every parameter again with
// the others as now fitted (the first fitted while another was unknown), then the continuous ones
// together, for each reading of a finite difference's [omega~]. first_round: each slip alone.
Score search_steps(const Search& steps, std::vector<Slip>& found, std::vector<Variant>* first_round) {
  Score now = steps.score(found);
  add_slips(steps, found, now, first_round);
  steps.refit_together(found);
  const auto fd = std::find_if(found.begin(), found.end(), [](const Slip& s) { return is_fd(s.variant) && !s.roundoff; });
  if (fd == found.end()) {
    steps.refine_jointly(found);
  } else {
    const std::size_t k = static_cast<std::size_t>(fd - found.begin());
    std::vector<std::future<std::pair<double, std::vector<Slip>>>> jobs;
    for (const char* reading : kReadings) {
      std::vector<Slip> f = found;
      f[k].reading = reading;
      jobs.push_back(side_by_side([&steps, f]() mutable {
        steps.refine_jointly(f);
        return std::make_pair(steps.score(f).max, f);
      }));
    }
    double best = kInf;
    for (auto& j : jobs) {
      auto [m, f] = j.get();
      if (m < best) best = m, found = f;
    }
  }
  return steps.score(found);
}

// The search on their steps, over windows of them: 16 steps at the start, the middle and the end
// of each mode interval.
Search on_windows(const Search& whole) {
  constexpr std::size_t kWindow = 16;
  Search steps = whole;
  steps.on_defects = true;
  const std::vector<std::size_t> interval = interval_of_each(whole.v.intervals, whole.theirs.t);
  for (std::size_t a = 0; a + 1 < interval.size();) {
    std::size_t b = a;
    while (b + 1 < interval.size() && interval[b + 1] == interval[a]) ++b;
    b = std::min(b + 1, interval.size() - 1);  // (the interval's last step ends in the next)
    if (b - a <= 3 * kWindow) {
      steps.windows.emplace_back(a, b);
      steps.middles.emplace_back(a, b);
    } else {
      const std::size_t mid = (a + b) / 2;
      steps.windows.emplace_back(a, a + kWindow);
      steps.windows.emplace_back(mid - kWindow / 2, mid + kWindow / 2);
      steps.windows.emplace_back(b - kWindow, b);
      steps.middles.emplace_back(mid - kWindow / 2, mid + kWindow / 2);
    }
    a = b;
  }
  return steps;
}

// Told apart on their steps (issue 40.4): the sets that fit their steps as well as the one named
// from them, with as many slips: each slip named replaced by each other slip, fitted on the
// windows on top of the rest, checked on every step and over the whole run. (At 17 digits none
// does but the named set written another way, below; at 5 digits others may: K written 0.00556 and
// the gains rounded to 5 decimals, which differ in P by 3e-6 N m s.)
// alone: each slip fitted alone on the windows on top of the first `given` of found (the greedy
// search's first round), which is the fit where found holds one slip more.
std::vector<std::vector<Slip>> equally_on_steps(const Search& whole, const std::vector<Slip>& found,
                                                const std::vector<Variant>& alone, std::size_t given) {
  const Search steps = on_windows(whole);
  Search every = steps;
  every.windows.clear();
  std::vector<std::future<std::optional<std::vector<Slip>>>> jobs;
  for (std::size_t k = 0; k < found.size(); ++k) {
    // (RK4's step is the whole run's to tell, and the MRP sets' are read from them)
    if (found[k].variant == "rk4-step" || found[k].variant == "no-mrp-switch") continue;
    const std::vector<Slip> others = without(found, k);
    for (const std::string& name : variant_names()) {
      if (name == found[k].variant || clashes(name, others)) continue;
      const auto first = std::find_if(alone.begin(), alone.end(), [&](const Variant& a) { return a.name == name; });
      const bool fitted = others.size() == given && first != alone.end();
      jobs.push_back(side_by_side([&whole, &steps, &every, others, name, fitted, first]() -> std::optional<std::vector<Slip>> {
        const Variant f = fitted ? *first : steps.fit(name, others);
        if (!(f.max_error_rad <= 1.0)) return std::nullopt;
        std::vector<Slip> alt = others;
        alt.push_back(f.fit);
        if (!(every.score(alt).max <= 1.0)) return std::nullopt;
        // and the whole run within the tolerance, as the set named is: where their steps cannot
        // tell two sets, their run may (the LMO rate 0.000884796 in float32 and the mu rate, 3e-6
        // rad apart over 3300 s)
        if (!(whole.score(alt).max <= whole.v.tolerance_rad)) return std::nullopt;
        return alt;
      }));
    }
  }
  std::vector<std::vector<Slip>> out;
  for (auto& j : jobs)
    if (std::optional<std::vector<Slip>> alt = j.get()) out.push_back(std::move(*alt));
  return out;
}

// The slips from the local defects (issue 40): each slip's one-step signature, its parameters
// fitted on their steps with every other slip found, jointly. Named only when together they
// bring every step to its floor; then returned (else nothing: the whole run decides). Each must
// be needed: without it, some step is beyond its floor again. The greedy search works on the
// windows (a tenth of the steps) from the slip that alone cuts the defects most, its set scored on
// every step; where that fails (the first slip takes up what two others make together: a GMO
// radius for an LMO radius beside a finite difference), it starts again on the windows from each
// of the next six.
// alone: each slip alone as fitted on their steps (for the report's table).
std::optional<std::vector<Slip>> slips_from_defects(const Search& whole, const std::vector<Slip>& given,
                                                    std::vector<Variant>& alone) {
  const Validation& v = whole.v;
  if (!v.defects.unavailable.empty() || !v.defects.first_beyond) return std::nullopt;
  constexpr std::size_t kStarts = 6;  // the greedy search's other starts (see above)
  const Search steps = on_windows(whole);
  Search every = steps;
  every.windows.clear();
  // On the windows, checked on every step; where that fails, the other starts on the windows, each
  // checked on every step. (A search on every step is not made: since the windows hold the steps
  // to the mode switches, no file of the suite needs it, the coupled triple included.)
  std::vector<Slip> found = given;
  search_steps(steps, found, &alone);
  Score now = every.score(found);
  // (the first search's own start left out: of two slips that cut the defects alike, a written
  // LMO Omega and theta0 that both move the switches, it took the first)
  const std::string took = found.size() > given.size() ? found[given.size()].variant : "";
  std::vector<Variant> ranked;
  for (const Variant& a : alone)
    if (a.fit.variant != took) ranked.push_back(a);
  std::stable_sort(ranked.begin(), ranked.end(), [](const Variant& a, const Variant& b) { return a.max_error_rad < b.max_error_rad; });
  for (std::size_t start = 0; start < ranked.size() && start < kStarts && !(now.max <= 1.0); ++start) {
    if (!std::isfinite(ranked[start].max_error_rad)) break;
    std::vector<Slip> f = given;
    f.push_back(ranked[start].fit);
    search_steps(steps, f, nullptr);
    const Score sc = every.score(f);
    if (sc.max < now.max) found = f, now = sc;
  }
  if (!(now.max <= 1.0)) return std::nullopt;
  for (std::size_t k = found.size(); k-- > 0;) {
    // (RK4's step stays for the whole run to tell: see below)
    if (found.size() == 1 || found[k].variant == "no-mrp-switch" || found[k].variant == "rk4-step") continue;
    const std::vector<Slip> others = without(found, k);
    if (every.score(others).max <= 1.0) found = others;
  }
  // RK4's own step: below their floor every finer step fits one step as well (its truncation in
  // one step is far below that of the run), so the whole run tells it apart, or bounds it, on top
  // of the others as their steps named them; where it does not bring the run within the
  // tolerance, the whole-run search decides.
  const auto step = std::find_if(found.begin(), found.end(), [](const Slip& s) { return s.variant == "rk4-step"; });
  if (step == found.end()) return found;
  std::vector<Slip> others = without(found, static_cast<std::size_t>(step - found.begin()));
  const Variant fitted = whole.fit("rk4-step", others);
  if (!(fitted.max_error_rad <= v.tolerance_rad)) return std::nullopt;
  others.push_back(fitted.fit);
  return others;
}

}  // namespace

void diagnose(Validation& v, const Scenario& scenario, const Scenario& base, const Trajectory& theirs) {
  const Search search{v, scenario, base, theirs, false, {}};
  std::vector<Slip> found;
  // A run that never switches MRP sets is found from the sets, not from the attitudes. It is rerun
  // (RK4 in the long set, whose error is not the short set's: 5e-12 rad over the mission) only
  // where that brings the attitudes nearer theirs: a continuous MRP path written from a switching
  // integration has the switching run's attitudes, and the rerun would move them (issue 32.2).
  const bool unswitched = v.mrp_set.convention == "never" && scenario.switch_mrp;
  const Slip no_switch{"no-mrp-switch", std::nullopt, "", false};
  if (unswitched && search.score({no_switch}).max < v.rk4_difference_rad) found.push_back(no_switch);
  if (unswitched) v.no_mrp_switch_rerun = !found.empty();
  // their difference from RK4 in each interval, as validate measured it
  std::vector<double> rk4_by_interval;
  for (const Interval& in : v.intervals) rk4_by_interval.push_back(in.max_rk4_difference_rad);
  Score now = found.empty() ? Score{v.rk4_difference_rad, 0.0, rk4_by_interval} : search.score(found);
  // From their own steps where they tell (issue 40); else over the whole run, as before.
  std::vector<Variant> alone_on_steps;
  const std::size_t given_size = found.size();
  const std::optional<std::vector<Slip>> by_steps = slips_from_defects(search, found, alone_on_steps);
  v.diagnosis_from = by_steps ? "steps" : "run";
  if (by_steps) {
    found = *by_steps;
    now = search.score(found);
    // each slip alone over the whole run (the report's table), with the parameter their steps gave
    // it: as found, else as fitted alone on their steps (one run each, not a search)
    std::vector<std::future<Variant>> jobs;
    for (const Variant& a : alone_on_steps)
      jobs.push_back(side_by_side([&search, &found, a] {
        const auto it = std::find_if(found.begin(), found.end(), [&](const Slip& s) { return s.variant == a.name; });
        Variant x{a.name, kInf, it == found.end() ? a.fit : *it, {}, a.no_fit};
        if (!std::isfinite(a.max_error_rad) && it == found.end()) return x;  // no fit on their steps, and why
        const Score sc = search.score({x.fit});
        x.max_error_rad = sc.max, x.interval_max_rad = sc.by_interval;
        return x;
      }));
    for (auto& j : jobs) v.variants.push_back(j.get());
  } else {
    add_slips(search, found, now, &v.variants);
  }
  double left = now.max;
  // Each slip must be needed: without it (the others as fitted) what is left at least doubles,
  // or some interval it explains goes beyond the tolerance again. (no-mrp-switch stands: it was
  // found from the sets, where the attitudes may agree, and is rerun only where it brings them nearer.)
  // (Found from their steps, each was needed there: kept.)
  for (std::size_t k = found.size(); k-- > 0 && !by_steps;) {
    if (found.size() == 1) break;
    if (found[k].variant == "no-mrp-switch") continue;
    std::vector<Slip> others = without(found, k);
    const Score without_it = search.score(others);
    bool explains = false;
    for (std::size_t i = 0; i < now.by_interval.size() && i < without_it.by_interval.size(); ++i)
      explains = explains || (v.intervals[i].samples > 0 && now.by_interval[i] <= v.tolerance_rad &&
                              without_it.by_interval[i] > v.tolerance_rad);
    if (without_it.max < 2.0 * std::max(left, v.tolerance_rad) && !explains) {
      found = std::move(others);
      now = without_it, left = without_it.max;  // what the slips kept leave, lower or not (review R5-09)
    }
  }
  // Roundoff is rough, a slip smooth: a central difference's roundoff feeds noise into the GMO
  // rate, and the attitude it leaves has third differences (consecutive samples equally spaced, in
  // the GMO intervals) of rms 8e-4 to 1.7e-3 of its largest value (measured on course solutions at
  // h = 1e-7 .. 1e-3 s), where a smooth GMO-only slip (the GMO inclination 1e-9 deg off) has 9e-6
  // (review R5-10). Named for its roundoff only when the residual there is at least 2e-4 that rough,
  // and rougher than their data's own rounding makes it (a rounding of spacing q: third
  // differences of rms sqrt(20 / 12) q; four times that).
  const auto rough_in_gmo = [&](const Run& fitted) {
    double largest = 0.0, sum2 = 0.0;
    std::size_t n = 0;
    const std::vector<std::size_t> at = interval_of_each(v.intervals, theirs.t);
    const auto d = [&](std::size_t i) -> Vec3 { return theirs.sigma_BN[i] - fitted.x[i].head<3>(); };
    for (std::size_t i = 0; i < theirs.t.size(); ++i) {
      if (v.intervals[at[i]].mode != "gmo") continue;
      largest = std::max(largest, d(i).norm());
      if (i < 3) continue;
      bool even = true;
      for (std::size_t j = i - 3; j < i && even; ++j)
        even = at[j] == at[i] && std::abs((theirs.t[j + 1] - theirs.t[j]) - (theirs.t[i] - theirs.t[i - 1])) <= 1e-9 &&
               d(j).norm() < 0.1;  // (not across a switch of either set)
      if (!even || d(i).norm() >= 0.1) continue;
      const Vec3 d3 = d(i) - 3.0 * d(i - 1) + 3.0 * d(i - 2) - d(i - 3);
      sum2 += d3.squaredNorm() / 3.0, ++n;
    }
    if (n < 20 || !(largest > 0.0)) return false;
    const double r3 = std::sqrt(sum2 / static_cast<double>(n));
    return r3 >= 2e-4 * largest && r3 >= 4.0 * std::sqrt(20.0 / 12.0) * v.sigma_resolution;
  };
  // A central difference fitted in its truncation range (h > 1e-3 s) that leaves their data
  // unexplained, where without it what is left is that rough: their difference is a central
  // difference's roundoff at an h below the fit's range (h = 1e-7 s read as 2.32 s, review R5-12),
  // not that slip: dropped, and named from its size below if that fits.
  for (std::size_t k = 0; k < found.size() && !(left <= v.tolerance_rad); ++k) {
    if (found[k].variant != "gmo-central-fd" || found[k].roundoff || !(found[k].parameter.value_or(0.0) > 1e-3)) continue;
    std::vector<Slip> others = without(found, k);
    try {
      if (!rough_in_gmo(run_at(with_slips(base, others), theirs.t))) continue;
    } catch (const std::exception&) {
      continue;
    }
    found = std::move(others);
    now = found.empty() ? Score{v.rk4_difference_rad, 0.0, rk4_by_interval} : search.score(found);
    left = now.max;
    break;
  }
  // Told apart (issue 40.4): a set with a written constant that brings the whole run within the
  // tolerance is named as explaining their data only when their data tells that constant from its
  // neighbours: the written values next to it (written_values, by value), each with the set's
  // other constants at the three written values nearest theirs, must leave some sample beyond the
  // tolerance. Where one does not, the two fit equally: both are reported (equally_fitting), with
  // how far apart their runs are (a resolution that would tell them apart), and neither explains.
  // (From their steps, each slip named replaced by each other one instead: equally_on_steps.)
  // the largest angle between the runs with the slips found and with `other`, at their samples
  const auto apart_from_found = [&](const std::vector<Slip>& other) {
    double apart = 0.0;
    try {
      const Run a = run_at(with_slips(base, found), theirs.t), b = run_at(with_slips(base, other), theirs.t);
      for (std::size_t i = 0; i < a.x.size(); ++i) apart = std::max(apart, angle(a.x[i].head<3>(), b.x[i].head<3>()));
    } catch (const std::exception&) {
    }
    return apart;
  };
  // (From their steps: each slip replaced by another, equally_on_steps, where their data leave
  // the floors above roundoff. At roundoff, two sets fit every step alike only where two slips'
  // one-step signatures are one, which no two entries of the table have: the GMO's Omega is left
  // out for that.)
  if (by_steps && !v.defects.floors_at_roundoff)
    for (std::vector<Slip>& alt : equally_on_steps(search, found, alone_on_steps, given_size)) {
      const double apart = apart_from_found(alt);
      // (a set whose run is the named set's to the bit is that set written another way: P typed
      // 0.167 with the gains then rounded to 4 decimals is K = 0.0056 and P = 0.167 typed)
      if (apart == 0.0) continue;
      v.told_apart_by_rad = v.told_apart_by_rad ? std::min(*v.told_apart_by_rad, apart) : apart;
      v.equally_fitting.push_back(std::move(alt));
    }
  if (!by_steps && left <= v.tolerance_rad) {
    std::vector<std::size_t> constants;
    for (std::size_t k = 0; k < found.size(); ++k)
      if (is_written(found[k].variant) && found[k].parameter) constants.push_back(k);
    for (std::size_t k : constants) {
      std::vector<std::pair<int, double>> w = written_values(stated_constant(base, found[k].variant));
      std::sort(w.begin(), w.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
      const auto at = std::find_if(w.begin(), w.end(), [&](const auto& x) { return x.second == *found[k].parameter; });
      if (at == w.end()) continue;
      std::vector<double> next;
      if (at != w.begin()) next.push_back(std::prev(at)->second);
      if (std::next(at) != w.end()) next.push_back(std::next(at)->second);
      for (double x : next) {
        // the others at each of their three nearest written values (one other constant at most
        // in the sets named: three tries)
        std::vector<std::vector<Slip>> tries(1, found);
        tries[0][k].parameter = x;
        for (std::size_t j : constants) {
          if (j == k) continue;
          std::vector<std::vector<Slip>> more;
          for (const auto& t : tries)
            for (const auto& [d, y] : nearest_written(stated_constant(base, found[j].variant), *found[j].parameter, 3)) {
              more.push_back(t);
              more.back()[j].parameter = y;
            }
          tries = std::move(more);
        }
        for (const std::vector<Slip>& t : tries) {
          if (!(search.score(t).max <= v.tolerance_rad)) continue;
          const double apart = apart_from_found(t);
          v.equally_fitting.push_back(t);
          v.told_apart_by_rad = v.told_apart_by_rad ? std::min(*v.told_apart_by_rad, apart) : apart;
          break;
        }
        if (!v.equally_fitting.empty()) break;
      }
      if (!v.equally_fitting.empty()) break;
    }
    // A rate as written (w0 + dw) against the stated rate with that orbit's theta0 moved: over a
    // span of their data a phase is much of what a rate makes (dw t), and code with theta0 off
    // in a late digit (249.99994 deg) fits as a rate, by 8 decimals, as well as one with the rate
    // off. The phase tried: dw t at the middle of their samples, then a golden-section search
    // within a factor of two of it.
    for (std::size_t k = 0; k < found.size() && v.equally_fitting.empty(); ++k) {
      const std::string& rate = found[k].variant;
      if ((rate != "lmo-rate" && rate != "gmo-rate") || !found[k].parameter) continue;
      const double dw = *found[k].parameter - stated_constant(base, found[k].variant);
      const double t_mid = 0.5 * (theirs.t.front() + theirs.t.back());
      const std::string phase = rate == "lmo-rate" ? "lmo-phase" : "gmo-phase";
      std::vector<Slip> alt = without(found, k);
      alt.push_back(Slip{phase, 0.0, "", false});
      double best = kInf, best_d = 0.0;
      const auto at = [&](double d) {
        alt.back().parameter = d;
        const double m = search.score(alt).max;
        if (m < best) best = m, best_d = d;
        return m;
      };
      const double d0 = dw * t_mid * 180.0 / std::numbers::pi;
      if (!(d0 != 0.0)) continue;
      Search::golden(at, 0.5 * d0, 2.0 * d0, 12);
      if (!(best <= v.tolerance_rad)) continue;
      alt.back().parameter = best_d;
      v.equally_fitting.push_back(alt);
      v.told_apart_by_rad = apart_from_found(alt);
    }
  }
  // The intervals each slip explains, and those that stay unexplained.
  v.explains.assign(found.size(), {});
  for (std::size_t k = 0; k < found.size() && found.size() > 1; ++k) {
    const Score without_it = search.score(without(found, k));
    for (std::size_t i = 0; i < now.by_interval.size(); ++i)
      if (v.intervals[i].samples > 0 && now.by_interval[i] <= v.tolerance_rad && without_it.by_interval[i] > v.tolerance_rad)
        v.explains[k].push_back(i);
  }
  if (found.size() == 1)  // alone, it explains what it brings within the tolerance
    for (std::size_t i = 0; i < now.by_interval.size(); ++i)
      if (v.intervals[i].samples > 0 && now.by_interval[i] <= v.tolerance_rad && rk4_by_interval[i] > v.tolerance_rad)
        v.explains[0].push_back(i);
  v.unexplained_intervals = search.beyond(found.empty() ? rk4_by_interval : now.by_interval);
  // A central difference at h <= 1e-3 s moves sigma by its roundoff (eps / h; its truncation
  // error, h^2, is far below): named so, its reading meaningless there.
  std::vector<Slip> rerun = found;
  for (Slip& s : found)
    if (s.variant == "gmo-central-fd" && s.parameter && *s.parameter <= 1e-3) s.roundoff = true, s.reading.clear();
  // Roundoff that no rerun reproduces sample by sample still has a size that one does: an
  // unexplained difference at that size is named for it (and not rerun).
  const bool has_fd = std::any_of(found.begin(), found.end(), [](const Slip& s) { return is_fd(s.variant); });
  // (up to the roundoff of h = 1e-7 s, 2.5e-8 rad: the roughness below tells it from a slip)
  const bool size_only = left > v.tolerance_rad && left <= 1e-7 && !has_fd;
  // RK4 with the fitted slips (for the per-sample residual, and what roundoff is measured from)
  const Run fitted = size_only || !found.empty() ? run_at(with_slips(base, rerun), theirs.t) : Run{};
  // their data against it, sample by sample: what the slips leave
  const std::vector<double> residual =
      size_only || !found.empty() ? attitude_errors(theirs.sigma_BN, fitted.x) : std::vector<double>{};
  // The GMO rate acts in the GMO intervals only: a residual already there before the first of them
  // (or in a run without one) is not its roundoff, whatever its size (review R4-03).
  const auto before_first_gmo = [&] {
    double gmo_from = kInf;
    for (const Interval& in : v.intervals)
      if (in.mode == "gmo") gmo_from = std::min(gmo_from, in.t0);
    for (std::size_t i = 0; i < residual.size(); ++i)
      if (theirs.t[i] < gmo_from && residual[i] > v.tolerance_rad) return true;
    return gmo_from == kInf;
  };
  if (size_only && !before_first_gmo() && rough_in_gmo(fitted)) {
    const Run& plain = fitted;
    double best_gap = kInf, best_h = 0.0;
    for (double h : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
      std::vector<Slip> with = found;
      with.push_back(Slip{"gmo-central-fd", h, "", false});
      double effect = 0.0;
      try {
        const Run r = run_at(with_slips(base, with), theirs.t);
        for (std::size_t i = 0; i < r.x.size(); ++i) effect = std::max(effect, angle(r.x[i].head<3>(), plain.x[i].head<3>()));
      } catch (const std::exception&) {
        continue;
      }
      const double gap = std::abs(std::log(std::max(effect, 1e-300) / left));
      if (gap < best_gap) best_gap = gap, best_h = h * effect / left;  // roundoff goes as 1 / h
    }
    if (best_gap <= std::log(3.0)) found.push_back(Slip{"gmo-central-fd", best_h, "", true});
  }
  v.diagnosis = found;
  v.explains.resize(found.size());  // (a central difference named for its roundoff explains none)
  if (unswitched && !v.no_mrp_switch_rerun) {  // named from the sets, first; the attitudes left as they are
    v.diagnosis.insert(v.diagnosis.begin(), no_switch);
    v.explains.insert(v.explains.begin(), std::vector<std::size_t>{});
  }
  v.residual_rad = left;
  v.explained = !v.diagnosis.empty() && left <= v.tolerance_rad && v.equally_fitting.empty();
  if (!v.diagnosis.empty()) {
    v.best_variant = v.diagnosis.front().variant;
    v.best_residual = found.empty() ? v.rk4_difference : residual;
  }
}

}  // namespace detail

}  // namespace marsatt::studies
