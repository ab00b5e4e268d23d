#include "validate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/simulation.hpp"
#include "output.hpp"

namespace marsatt::app {

namespace {

const char* const kColumns[] = {"t", "sigma_BN_1", "sigma_BN_2", "sigma_BN_3", "omega_BN_B_1", "omega_BN_B_2", "omega_BN_B_3"};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\"");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\"");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) f.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

// The value of the last printed digit of a number as written ("0.123456789012" -> 1e-12).
double last_digit(const std::string& text) {
  const auto e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const int exponent = e == std::string::npos ? 0 : std::atoi(text.c_str() + e + 1);
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

// Each time's state, as a run of the scenario makes it. The control grid comes from the run
// itself (a sample every control period); a time between two control updates is reached by the
// same integrator from the last update with the torque held, the step sequence it would take.
struct GridSink final : SampleSink {
  std::vector<double> t;
  std::vector<State> x;
  std::vector<Vec3> u;
  std::vector<Mode> mode;
  void begin(long long n) override {
    const auto m = static_cast<std::size_t>(n);
    t.reserve(m);
    x.reserve(m);
    u.reserve(m);
    mode.reserve(m);
  }
  void record(const Sample& s) override {
    t.push_back(s.t);
    x.push_back(s.x);
    u.push_back(s.u_B);
    mode.push_back(s.mode);
  }
};

struct Run {
  std::vector<State> x;  // at their times
  std::vector<Mode> mode;
  std::vector<ModeSwitch> switches;
};

Run run_at(const Scenario& s, const std::vector<double>& times) {
  SimulationConfig cfg = s.simulation();
  cfg.output_interval_s = cfg.control_period_s;
  const IntegratorConfig ic = s.integrator_config();
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(ic, body);
  GridSink grid;
  const SimulationResult r = simulate(cfg, *integ, &grid);
  Run out;
  out.switches = r.mode_switches;
  out.x.reserve(times.size());
  out.mode.reserve(times.size());
  const double tc = cfg.control_period_s;
  std::unique_ptr<Integrator> side;
  for (double t : times) {
    auto k = static_cast<std::size_t>(std::min<double>(std::floor(t / tc + 1e-9), static_cast<double>(grid.t.size() - 1)));
    if (std::abs(grid.t[k] - t) <= 1e-9 * std::max(1.0, t)) {
      out.x.push_back(grid.x[k]);
    } else {
      if (!side) side = make_integrator(ic, body);
      side->reset(grid.t[k], grid.x[k]);
      side->hold_input(grid.u[k]);
      side->advance(t);
      out.x.push_back(side->state());
    }
    out.mode.push_back(grid.mode[k]);
  }
  return out;
}

double angle(const Vec3& a, const Vec3& b) { return mrp_principal_angle(sub_mrp(a, b)); }

// The attitude error: the principal angle, whichever MRP set each side holds.
std::vector<double> attitude_errors(const std::vector<Vec3>& theirs, const std::vector<State>& ours) {
  std::vector<double> d(theirs.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = angle(theirs[i], ours[i].head<3>());
  return d;
}

// The difference of two runs of one problem: the principal angle when both hold the same MRP
// set, else the distance between the two sets' vectors (~1 to 2): a run that switches at other
// times, or never, differs from one that switches at |sigma| = 1 even when the attitude agrees.
std::vector<double> differences(const std::vector<Vec3>& theirs, const std::vector<State>& ours) {
  std::vector<double> d(theirs.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vec3 s = ours[i].head<3>();
    const double gap = (theirs[i] - s).norm();
    const bool same_set = gap <= (theirs[i] - mrp_shadow(s)).norm();
    d[i] = same_set ? angle(theirs[i], s) : gap;
  }
  return d;
}

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

std::string g(double v) { return fmt::format("{:.2g}", v); }

}  // namespace

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = {"mu-rates",       "stagewise-control", "gmo-backward-fd",
                                                 "gmo-forward-fd", "gmo-central-fd",    "gmo-dr-reversed",
                                                 "no-mrp-switch",  "rk4-step"};
  return names;
}

Scenario with_variant(Scenario s, const std::string& name, double parameter) {
  if (name == "mu-rates") s.orbit_rates = "from_mu";
  else if (name == "stagewise-control") s.timing = "stagewise";
  else if (name == "gmo-backward-fd") s.gmo_rate = "backward", s.gmo_rate_h_s = parameter;
  else if (name == "gmo-forward-fd") s.gmo_rate = "forward", s.gmo_rate_h_s = parameter;
  else if (name == "gmo-central-fd") s.gmo_rate = "central", s.gmo_rate_h_s = parameter;
  else if (name == "gmo-dr-reversed") s.gmo_dr = "lmo_minus_gmo";
  else if (name == "no-mrp-switch") s.switch_mrp = false;
  else if (name == "rk4-step") s.dt_s = parameter;
  else throw InputError(name + ": not a variant");
  return s;
}

std::map<std::string, std::string> parse_column_map(const std::string& spec) {
  std::map<std::string, std::string> m;
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto eq = item.find('=');
    const std::string key = trim(item.substr(0, eq));
    if (eq == std::string::npos || trim(item.substr(eq + 1)).empty())
      throw InputError("--columns: \"" + item + "\" is not NAME=THEIRS (for example t=time,sigma_BN_1=s1)");
    if (std::find(std::begin(kColumns), std::end(kColumns), key) == std::end(kColumns))
      throw InputError("--columns: \"" + key + "\" is not one of t, sigma_BN_1..3, omega_BN_B_1..3");
    m[key] = trim(item.substr(eq + 1));
  }
  return m;
}

Trajectory read_trajectory(const std::string& path, const ReadOptions& o, const Scenario& scenario) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the trajectory file");
  Trajectory tr;
  tr.source = path;
  std::string line;
  long n = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++n;
    if (!trim(line).empty() && trim(line)[0] != '#') header = split(line);
  }
  if (header.empty()) throw InputError(path + ": empty file (expected a header line and samples)");
  auto column = [&](const char* name, bool required) -> int {
    const auto m = o.columns.find(name);
    const std::string want = m != o.columns.end() ? m->second : name;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == want) return static_cast<int>(i);
    if (required)
      throw InputError(fmt::format("{}:{}: no column \"{}\"{} (the header has: {}; map names with --columns)", path, n,
                                   want, m != o.columns.end() ? std::string(" for ") + name : "",
                                   fmt::join(header, ", ")));
    return -1;
  };
  int ci[7];
  for (int k = 0; k < 4; ++k) ci[k] = column(kColumns[k], true);
  for (int k = 4; k < 7; ++k) ci[k] = column(kColumns[k], false);
  const bool any_rate = ci[4] >= 0 || ci[5] >= 0 || ci[6] >= 0;
  if (any_rate)
    for (int k = 4; k < 7; ++k) (void)column(kColumns[k], true);  // all three or none
  const SimulationConfig cfg = scenario.simulation();
  const double scale = o.rate_deg_s ? kPi / 180.0 : 1.0;
  std::vector<double> digits;  // the last printed digit of each sigma value
  while (std::getline(in, line)) {
    ++n;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    double v[7] = {};
    for (int k = 0; k < (any_rate ? 7 : 4); ++k) {
      const auto c = static_cast<std::size_t>(ci[k]);
      if (c >= f.size()) throw InputError(fmt::format("{}:{}: the row has {} fields, the header {}", path, n, f.size(), header.size()));
      char* end = nullptr;
      v[k] = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || end == nullptr || *end != '\0')
        throw InputError(fmt::format("{}:{}: {} = \"{}\" is not a number", path, n, header[c], f[c]));
      if (!std::isfinite(v[k])) throw InputError(fmt::format("{}:{}: {} = {} is not finite", path, n, header[c], f[c]));
      if (k >= 1 && k <= 3) digits.push_back(last_digit(f[c]));
    }
    const double t = v[0];
    if (t < -1e-9 || t > cfg.final_time_s * (1.0 + 1e-12) + 1e-9)
      throw InputError(fmt::format("{}:{}: t = {} s is outside the run (0 to {} s)", path, n, t, cfg.final_time_s));
    if (!tr.t.empty() && !(t > tr.t.back()))
      throw InputError(fmt::format("{}:{}: t = {} s does not come after the previous sample's {} s", path, n, t, tr.t.back()));
    const Vec3 sigma(v[1], v[2], v[3]);
    // A trajectory that never switches is continuous through |sigma| = 1; a row beyond 1 that
    // jumps from the one before cannot be either set of a switching run.
    if (scenario.switch_mrp && sigma.norm() > 1.0 + 1e-9 &&
        (tr.sigma_BN.empty() || (sigma - tr.sigma_BN.back()).norm() > 0.5))
      throw InputError(fmt::format("{}:{}: |sigma_BN| = {:.6g} > 1 where the short set is expected (t = {} s)", path, n,
                                   sigma.norm(), t));
    tr.t.push_back(std::max(t, 0.0));
    tr.sigma_BN.push_back(sigma);
    if (any_rate) tr.omega_BN_B.push_back(Vec3(v[4], v[5], v[6]) * scale);
    tr.line.push_back(n);
  }
  if (tr.t.empty()) throw InputError(path + ": no samples after the header");
  // The typical printed precision: the median, since 0.5 printed as the shortest round trip is
  // exact, not +-0.05 (fixed-decimal output gives every value the same last digit).
  std::nth_element(digits.begin(), digits.begin() + static_cast<long>(digits.size() / 2), digits.end());
  tr.quantum = digits[digits.size() / 2];
  return tr;
}

Validation validate(const Scenario& scenario, const Trajectory& theirs, double dt_s) {
  Validation v;
  v.dt_s = dt_s;
  Scenario base = scenario;
  base.integrator = "rk4";
  base.method.reset();
  base.dt_s = dt_s;
  base.key_lines.clear();
  (void)base.integrator_config();
  // The truth: erk fehlberg8 at an eighth of the control period (the mission's converged run,
  // 4e-14 from the same at h/16).
  Scenario truth_s = base;
  truth_s.integrator = "erk";
  truth_s.method = "fehlberg8";
  truth_s.dt_s = scenario.control_period_s / 8.0;
  auto truth_job = std::async(std::launch::async, [&] { return run_at(truth_s, theirs.t); });
  const Run rk4 = run_at(base, theirs.t);
  const Run truth = truth_job.get();
  v.attitude_error = attitude_errors(theirs.sigma_BN, truth.x);
  v.rk4_difference = differences(theirs.sigma_BN, rk4.x);
  v.truncation.resize(theirs.t.size());
  for (std::size_t i = 0; i < theirs.t.size(); ++i) v.truncation[i] = angle(rk4.x[i].head<3>(), truth.x[i].head<3>());
  for (Mode m : truth.mode) v.modes.emplace_back(mode_name(m));
  const auto worst = std::max_element(v.attitude_error.begin(), v.attitude_error.end());
  v.max_attitude_error_rad = *worst;
  v.max_at_s = theirs.t[static_cast<std::size_t>(worst - v.attitude_error.begin())];
  if (!theirs.omega_BN_B.empty()) {
    v.rate_error.resize(theirs.t.size());
    for (std::size_t i = 0; i < theirs.t.size(); ++i) v.rate_error[i] = (theirs.omega_BN_B[i] - truth.x[i].tail<3>()).norm();
    v.max_rate_error_rad_s = max_of(v.rate_error);
  }
  v.truncation_error_rad = max_of(v.truncation);
  v.rk4_difference_rad = max_of(v.rk4_difference);
  // RK4 at dt, written by other code: roundoff (the independent solution in tests/independent
  // differs by 1.3e-15 over the mission; the floor is a thousand times that), the printed digits
  // (an MRP off by q in each component is ~4 sqrt(3) q in angle, three times that), and a
  // thousandth of RK4's own truncation error.
  v.tolerance_rad = std::max({2e-12, 3.0 * 4.0 * std::sqrt(3.0) * theirs.quantum, 1e-3 * v.truncation_error_rad});
  v.consistent = v.rk4_difference_rad <= v.tolerance_rad;

  // The mode intervals, from the truth's timeline.
  const double tf = scenario.final_time_s;
  for (std::size_t k = 0; k < truth.switches.size(); ++k) {
    Interval in{truth.switches[k].t, k + 1 < truth.switches.size() ? truth.switches[k + 1].t : tf,
                std::string(mode_name(truth.switches[k].mode))};
    for (std::size_t i = 0; i < theirs.t.size(); ++i) {
      const double t = theirs.t[i];
      const bool inside = t >= in.t0 && (t < in.t1 || (k + 1 == truth.switches.size() && t <= in.t1));
      if (!inside) continue;
      if (v.attitude_error[i] > in.max_error_rad) in.max_error_rad = v.attitude_error[i], in.max_at_s = t;
      in.max_rk4_difference_rad = std::max(in.max_rk4_difference_rad, v.rk4_difference[i]);
    }
    v.intervals.push_back(in);
  }
  for (std::size_t k = 0; k < v.intervals.size() && !v.consistent; ++k)
    if (v.intervals[k].max_rk4_difference_rad > v.tolerance_rad) {
      v.first_interval = k;
      break;
    }

  // The variants, each RK4 at dt with one slip; fitted parameters by a search on a log scale.
  auto residual = [&](const std::string& name, double p) {
    try {
      return max_of(differences(theirs.sigma_BN, run_at(with_variant(base, name, p), theirs.t).x));
    } catch (const std::exception&) {  // a variant that cannot run (a step that does not divide) explains nothing
      return std::numeric_limits<double>::infinity();
    }
  };
  // Each variant on its own thread (pure runs, each with its own integrator).
  auto score = [&](const std::string& name) {
    Variant var{name, 0.0, "", 0.0};
    if (name.rfind("gmo-", 0) == 0 && name.size() > 3 && name.substr(name.size() - 3) == "-fd") {
      // h from 1e-6 to 100 s by decades, then golden-section on log10 h within a decade of the best
      double best_x = -6.0, best_r = residual(name, 1e-6);
      for (double x = -5.0; x <= 2.0 + 1e-9; x += 1.0) {
        const double r = residual(name, std::pow(10.0, x));
        if (r < best_r) best_r = r, best_x = x;
      }
      double a = best_x - 1.0, b = best_x + 1.0;
      const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
      double c = b - phi * (b - a), d = a + phi * (b - a);
      double rc = residual(name, std::pow(10.0, c)), rd = residual(name, std::pow(10.0, d));
      for (int it = 0; it < 16; ++it) {
        if (rc < rd) b = d, d = c, rd = rc, c = b - phi * (b - a), rc = residual(name, std::pow(10.0, c));
        else a = c, c = d, rc = rd, d = a + phi * (b - a), rd = residual(name, std::pow(10.0, d));
      }
      const double x = rc < rd ? c : d;
      const double r = std::min(rc, rd);
      if (r < best_r) best_r = r, best_x = x;
      var.max_error_rad = best_r;
      var.value = std::pow(10.0, best_x);
      var.parameter = fmt::format("h = {:.3g} s", var.value);
    } else if (name == "rk4-step") {
      // RK4's error goes as dt^4: their error against the truth points at the step; try the
      // divisors of the control period around it.
      const double tc = scenario.control_period_s;
      const double guess = dt_s * std::pow(std::max(v.max_attitude_error_rad, 1e-300) / std::max(v.truncation_error_rad, 1e-300), 0.25);
      const double n_guess = std::clamp(tc / guess, 1.0, 1000.0);
      double best_r = std::numeric_limits<double>::infinity(), best_dt = dt_s;
      for (long n = std::max(1L, static_cast<long>(std::floor(n_guess)) - 1); n <= static_cast<long>(std::ceil(n_guess)) + 1; ++n) {
        const double dt = tc / static_cast<double>(n);
        if (std::abs(dt - dt_s) <= 1e-12 * dt_s) continue;  // that is not a variant
        const double r = residual(name, dt);
        if (r < best_r) best_r = r, best_dt = dt;
      }
      var.max_error_rad = best_r;
      var.value = best_dt;
      var.parameter = fmt::format("dt = {:.6g} s", best_dt);
    } else {
      var.max_error_rad = residual(name, 0.0);
    }
    return var;
  };
  std::vector<std::future<Variant>> jobs;
  for (const std::string& name : variant_names()) jobs.push_back(std::async(std::launch::async, score, name));
  for (auto& j : jobs) v.variants.push_back(j.get());
  std::vector<const Variant*> ranked;
  for (const Variant& x : v.variants) ranked.push_back(&x);
  std::stable_sort(ranked.begin(), ranked.end(), [](const Variant* a, const Variant* b) { return a->max_error_rad < b->max_error_rad; });
  const Variant* best = ranked.front();
  const double runner_up = ranked.size() > 1 ? ranked[1]->max_error_rad : std::numeric_limits<double>::infinity();
  // A variant explains their data when it brings the difference down to RK4's own noise, or to
  // a quarter of what it was and at least twice as far as any other variant does. (Other code
  // reads the finite-difference rate off [w~] differently, which leaves a few per cent: the
  // independent solution in tests/independent leaves 6 %.)
  const bool explains = best->max_error_rad <= v.tolerance_rad ||
                        (best->max_error_rad <= 0.25 * v.rk4_difference_rad && runner_up >= 2.0 * best->max_error_rad);
  if (!v.consistent && explains) {
    v.best_variant = best->name;
    // the per-sample residual of the fit the score came from (the unrounded h or dt)
    const Run r = run_at(with_variant(base, best->name, best->value), theirs.t);
    v.best_residual = differences(theirs.sigma_BN, r.x);
  }
  return v;
}

std::string Validation::verdict_text() const {
  if (consistent)
    return fmt::format("consistent with RK4 at dt = {} s (error {} rad, truncation {})", dt_s, g(max_attitude_error_rad),
                       g(truncation_error_rad));
  return fmt::format("beyond truncation error by a factor {}: a modelling difference ({} rad from RK4 at dt = {} s, "
                     "whose truncation error is {} rad)",
                     g(rk4_difference_rad / std::max(truncation_error_rad, 1e-300)), g(rk4_difference_rad), dt_s,
                     g(truncation_error_rad));
}

std::string validation_json(const Validation& v) {
  nlohmann::ordered_json j;
  j["max_attitude_error_rad"] = v.max_attitude_error_rad;
  j["max_at_s"] = v.max_at_s;
  j["max_rate_error_rad_s"] = v.max_rate_error_rad_s ? nlohmann::ordered_json(*v.max_rate_error_rad_s) : nullptr;
  j["truncation_error_rad"] = v.truncation_error_rad;
  j["rk4_difference_rad"] = v.rk4_difference_rad;
  j["tolerance_rad"] = v.tolerance_rad;
  j["dt_s"] = v.dt_s;
  j["verdict"] = v.consistent ? "consistent" : "modelling";
  j["best_variant"] = v.best_variant ? nlohmann::ordered_json(*v.best_variant) : nullptr;
  j["variants"] = nlohmann::ordered_json::object();
  j["variant_parameters"] = nlohmann::ordered_json::object();
  for (const Variant& x : v.variants) {
    j["variants"][x.name] = std::isfinite(x.max_error_rad) ? nlohmann::ordered_json(x.max_error_rad) : nullptr;
    if (!x.parameter.empty()) j["variant_parameters"][x.name] = x.parameter;
  }
  j["intervals"] = nlohmann::ordered_json::array();
  for (const Interval& in : v.intervals)
    j["intervals"].push_back({{"t0", in.t0}, {"t1", in.t1}, {"mode", in.mode}, {"max_attitude_error_rad", in.max_error_rad},
                              {"max_at_s", in.max_at_s}, {"max_rk4_difference_rad", in.max_rk4_difference_rad}});
  j["first_interval"] = v.first_interval ? nlohmann::ordered_json(*v.first_interval + 1) : nullptr;
  return j.dump(2) + "\n";
}

std::string validation_text(const Validation& v, const Trajectory& theirs) {
  std::string o = fmt::format("marsatt validate: {} ({} samples, {} to {} s)\n", theirs.source, theirs.t.size(),
                              theirs.t.front(), theirs.t.back());
  o += fmt::format("  against the converged solution (erk fehlberg8, h = control period / 8):\n");
  o += fmt::format("    attitude error: max {:.3g} rad at t = {} s\n", v.max_attitude_error_rad, v.max_at_s);
  if (v.max_rate_error_rad_s) o += fmt::format("    rate error:     max {:.3g} rad/s\n", *v.max_rate_error_rad_s);
  o += "    per mode interval:\n";
  for (std::size_t k = 0; k < v.intervals.size(); ++k) {
    const Interval& in = v.intervals[k];
    o += fmt::format("      {} {:>6.0f} .. {:>6.0f} s  {:<6} max {:.3g} rad at {} s; from RK4 {:.3g}\n", k + 1, in.t0, in.t1,
                     in.mode, in.max_error_rad, in.max_at_s, in.max_rk4_difference_rad);
  }
  o += fmt::format("  verdict: {}\n", v.verdict_text());
  if (!v.consistent) {
    if (v.first_interval) {
      const Interval& in = v.intervals[*v.first_interval];
      o += fmt::format("    the difference starts in interval {} ({}, {:.0f} .. {:.0f} s)\n", *v.first_interval + 1, in.mode,
                       in.t0, in.t1);
    }
    o += "  diagnosis (RK4 at dt with one known slip; max difference from their data):\n";
    std::vector<Variant> sorted = v.variants;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Variant& a, const Variant& b) { return a.max_error_rad < b.max_error_rad; });
    for (const Variant& x : sorted)
      o += fmt::format("    {:<18} {:>10.3g} rad{}\n", x.name, x.max_error_rad, x.parameter.empty() ? "" : "  (" + x.parameter + ")");
    if (v.best_variant) {
      const auto it = std::find_if(v.variants.begin(), v.variants.end(), [&](const Variant& x) { return x.name == *v.best_variant; });
      o += fmt::format("  likely slip: {}{}: it explains their data to {:.2g} rad ({:.2g} of the difference)\n", *v.best_variant,
                       it->parameter.empty() ? "" : " (" + it->parameter + ")", it->max_error_rad,
                       it->max_error_rad / v.rk4_difference_rad);
    } else {
      o += "  likely slip: none of the known variants explains their data\n";
    }
  }
  return o;
}

std::string validation_csv(const Validation& v, const Trajectory& theirs) {
  std::string out = "t,mode,attitude_error_rad,rate_error_rad_s,rk4_difference_rad,rk4_truncation_rad,best_variant_residual_rad\n";
  for (std::size_t i = 0; i < theirs.t.size(); ++i) {
    out += fmt::format("{},{},{},", theirs.t[i], v.modes[i], v.attitude_error[i]);
    if (!v.rate_error.empty()) out += fmt::format("{}", v.rate_error[i]);
    out += fmt::format(",{},{},", v.rk4_difference[i], v.truncation[i]);
    if (!v.best_residual.empty()) out += fmt::format("{}", v.best_residual[i]);
    out += "\n";
  }
  return out;
}

void plot_validation(const Validation& v, const Trajectory& theirs, const std::string& png_path) {
  std::string data = "$V << EOD\n";
  for (std::size_t i = 0; i < theirs.t.size(); ++i)
    data += fmt::format("{} {} {} {} {}\n", theirs.t[i], std::max(v.attitude_error[i], 1e-17), std::max(v.truncation[i], 1e-17),
                        std::max(v.rk4_difference[i], 1e-17),
                        v.best_residual.empty() ? std::nan("") : std::max(v.best_residual[i], 1e-17));
  data += "EOD\n";
  std::string shading;
  for (std::size_t k = 0; k < v.intervals.size(); ++k) {
    const Interval& in = v.intervals[k];
    const char* color = in.mode == "sun" ? "#f0c000" : in.mode == "nadir" ? "#40a040" : "#4080e0";
    shading += fmt::format("set object {} rect from {},graph 0 to {},graph 1 behind fc rgb '{}' fs transparent solid 0.15 noborder\n",
                           k + 1, in.t0, in.t1, color);
  }
  std::string title = theirs.source + ": ";
  if (v.consistent) {
    title += fmt::format("consistent with RK4 at dt = {} s", v.dt_s);
  } else {
    title += fmt::format("a modelling difference, {}x RK4's truncation error", g(v.rk4_difference_rad / v.truncation_error_rad));
    const auto it = std::find_if(v.variants.begin(), v.variants.end(), [&](const Variant& x) { return v.best_variant && x.name == *v.best_variant; });
    title += it == v.variants.end() ? "; no known slip explains it"
                                    : "; likely slip " + it->name + (it->parameter.empty() ? "" : " (" + it->parameter + ")");
  }
  std::string plots = "$V u 1:2 w l lw 2 lc rgb 'black' t 'theirs - truth', '' u 1:3 w l lc rgb '#808080' t 'RK4 truncation (marsatt RK4 - truth)', "
                      "'' u 1:4 w l lc rgb '#d03030' t 'theirs - marsatt RK4'";
  if (v.best_variant) plots += ", '' u 1:5 w l lc rgb '#3060d0' t " + gnuplot_quoted("theirs - " + *v.best_variant);
  const std::string script = data + fmt::format(R"(set terminal pngcairo size 1100,600 font ',10'
set output @OUT@
set title {} noenhanced
set key outside bottom center horizontal noenhanced
set grid
set xrange [0:{}]
set logscale y
set format y '10^{{%L}}'
set xlabel 't [s]'
set ylabel 'attitude difference (principal angle) [rad]'
{}
plot {}
)",
                                                gnuplot_quoted(title + "  (shading: sun, nadir, gmo)"), v.intervals.back().t1,
                                                shading, plots);
  run_gnuplot(script, png_path);
}

}  // namespace marsatt::app
