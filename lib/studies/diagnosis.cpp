// marsatt validate, the diagnosis: each known slip of the course's problem run as RK4 at their
// dt with its parameter fitted (a finite-difference h and reading, a step, decimals), the best
// one kept, and the others searched on top of it while each halves what is left.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <map>

#include "parallel.hpp"
#include "validate_runs.hpp"

namespace marsatt::studies {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How a slip's parameter is searched (Search::fit and refit) and printed (Slip::detail).
enum class Param {
  none,       // no parameter: the slip is on or off
  fd_h,       // a finite difference's step h [s], over eight decades, with its reading of [omega~]
  rk4_step,   // RK4's step dt [s], among the divisors of the control period
  handoff_s,  // the hand-off's lead [s]: their dt and the control period's divisors
  decimals,   // the gains' decimals
  offset_steps,   // the reference frames' offset in control steps: -2, -1, +1, +2
  lmo_radius_km,  // an orbit's radius [km], near the course's: a late digit off (20424.29 for 20424.2)
  gmo_radius_km,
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
};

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
      {"lmo-radius", 0, Param::lmo_radius_km, [](Scenario& s, double r, const std::string&) { s.lmo.radius_km = r; }},
      {"gmo-radius", 0, Param::gmo_radius_km, [](Scenario& s, double r, const std::string&) { s.gmo.radius_km = r; }},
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

// Slips that cannot stand together: one finite difference, one set of orbit rates.
int group_of(const std::string& name) { return kind(name).group; }

}  // namespace

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const SlipKind& k : slip_kinds())
      if (std::string(k.name) != "no-mrp-switch") n.emplace_back(k.name);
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
    case Param::lmo_radius_km:
    case Param::gmo_radius_km: return fmt::format("r = {:.8g} km", p);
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

  std::vector<double> by_interval(const std::vector<double>& d) const {
    std::vector<double> m(v.intervals.size(), 0.0);
    for (std::size_t i = 0; i < d.size(); ++i) m[interval[i]] = std::max(m[interval[i]], d[i]);
    return m;
  }
  // the mode interval of each of their samples (v.intervals, from the truth's timeline)
  const std::vector<std::size_t> interval = interval_of_each(v.intervals, theirs.t);

  // Their data against RK4 at dt with these slips.
  Score score(const std::vector<Slip>& slips) const {
    try {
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
      if (v.intervals[k].samples > 0 && !(by[k] <= v.tolerance_rad)) out.push_back(k);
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
      double best_x = -6.0, best_r = at(-6.0);
      for (double x = -5.0; x <= 2.0 + 1e-9; x += 1.0) {
        const double r = at(x);
        if (r < best_r) best_r = r, best_x = x;
      }
      golden(at, best_x - 1.0, best_x + 1.0, 14);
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
    } else if (param == Param::lmo_radius_km || param == Param::gmo_radius_km) {
      fit_radius(best, name, param == Param::lmo_radius_km ? base.lmo.radius_km : base.gmo.radius_km);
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
             std::log10(p) - 0.3, std::log10(p) + 0.3, iterations);
      best.consider_round(best.out.fit);
    } else if (param == Param::rk4_step) {
      const double tc_theirs = with_slips(base, others).control_period_s;
      walk_steps(best, std::lround(tc_theirs / p), tc_theirs);
    } else if (param == Param::control_period_s) {
      fit_period(best, slip.variant, std::lround(scenario.control_period_s / p));
    } else if (param == Param::decimals) {
      for (double d : {p - 1.0, p + 1.0})
        if (d >= 1.0 && d <= 15.0) best.consider(Slip{slip.variant, d, "", false});
    } else {
      return fit(slip.variant, others);
    }
    return best.out;
  }

  // An orbit's radius r0 (1 + x): x over signed decades from 1e-7 to 1e-3 (a late digit of
  // 20424.2 km is 5e-6), a golden-section search on x within a decade of the best (12 steps: x to
  // 3 %, a metre of 20424.29 km), then r rounded to 0 to 3 decimals of a kilometre (their file
  // writes 20424.29, not 20424.2897).
  void fit_radius(Best& best, const std::string& name, double r0) const {
    auto at = [&](double x) { return best.consider(Slip{name, r0 * (1.0 + x), "", false}); };
    double best_x = 1e-8, best_r = kInf;
    for (double sign : {1.0, -1.0})
      for (int e = -7; e <= -3; ++e) {
        const double x = sign * std::pow(10.0, e), r = at(x);
        if (r < best_r) best_r = r, best_x = x;
      }
    golden(at, best_x / 10.0, best_x * 10.0, 12);
    const double r = *best.out.fit.parameter;
    for (double q : {1.0, 10.0, 100.0, 1000.0}) best.consider(Slip{name, std::round(r * q) / q, "", false});
  }

  // The rms difference of their first m samples from RK4 with these slips, run to the last of them.
  double prefix_rms(const std::vector<Slip>& slips, std::size_t m) const {
    try {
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
    if (!best.out.fit.parameter || !(best.out.max_error_rad <= v.tolerance_rad) || !(v.truncation_error_rad > 0.0))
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
    for (const char* reading : {"antisymmetric", "vee", "upper", "lower", "inertial"}) {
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

}  // namespace

void diagnose(Validation& v, const Scenario& scenario, const Scenario& base, const Trajectory& theirs) {
  const Search search{v, scenario, base, theirs};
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
  double left = now.max;
  for (int round = 0; round < 5 && left > v.tolerance_rad; ++round) {
    // Each slip not yet found, on top of those found, on its own thread (pure runs).
    std::vector<std::future<Variant>> jobs;
    for (const std::string& name : variant_names()) {
      const bool clash = std::any_of(found.begin(), found.end(), [&](const Slip& s) {
        return s.variant == name || (group_of(name) != 0 && group_of(name) == group_of(s.variant));
      });
      if (clash) continue;
      jobs.push_back(side_by_side([&search, &found, name] { return search.fit(name, found); }));
    }
    std::vector<Variant> scores;
    for (auto& j : jobs) scores.push_back(j.get());
    if (round == 0) v.variants = scores;  // each slip alone (on no-mrp-switch when found from the sets)
    if (scores.empty()) break;
    const Variant best = *std::min_element(scores.begin(), scores.end(),
                                           [](const Variant& a, const Variant& b) { return a.max_error_rad < b.max_error_rad; });
    // A slip is kept when it cuts what is left by a tenth or more, or (issue 32.6: one slip hides
    // another, which holds the maximum elsewhere) when it explains mode intervals on its own: it
    // brings the most intervals from beyond the tolerance to within it, and no interval's
    // difference grows by more than a tenth. Whether each is needed is checked at the end.
    const Variant* keep = best.max_error_rad <= 0.9 * left ? &best : nullptr;
    if (keep == nullptr) {
      std::size_t most = 0;
      for (const Variant& c : scores) {
        if (c.interval_max_rad.size() != now.by_interval.size()) continue;
        std::size_t explains = 0;
        bool grows = false;
        for (std::size_t k = 0; k < now.by_interval.size(); ++k) {
          if (v.intervals[k].samples == 0) continue;
          explains += now.by_interval[k] > v.tolerance_rad && c.interval_max_rad[k] <= v.tolerance_rad;
          grows = grows || !(c.interval_max_rad[k] <= 1.1 * std::max(now.by_interval[k], v.tolerance_rad));
        }
        if (!grows && explains > most) most = explains, keep = &c;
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
  // Each slip must be needed: without it (the others as fitted) what is left at least doubles,
  // or some interval it explains goes beyond the tolerance again. (no-mrp-switch stands: it was
  // found from the sets, where the attitudes may agree, and is rerun only where it brings them nearer.)
  for (std::size_t k = found.size(); k-- > 0;) {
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
      if (without_it.max < left) now = without_it, left = without_it.max;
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
  const bool size_only = left > v.tolerance_rad && left <= 1e-8 && !has_fd;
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
  if (size_only && !before_first_gmo()) {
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
  v.explained = !v.diagnosis.empty() && left <= v.tolerance_rad;
  if (!v.diagnosis.empty()) {
    v.best_variant = v.diagnosis.front().variant;
    v.best_residual = found.empty() ? v.rk4_difference : residual;
  }
}

}  // namespace detail

}  // namespace marsatt::studies
