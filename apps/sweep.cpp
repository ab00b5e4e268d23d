#include "sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <system_error>
#include <thread>

#include <unistd.h>

#include "compare.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/random.hpp"
#include "output.hpp"
#include "scenario_toml.hpp"

namespace marsatt::app {

namespace {

// The stream of each dispersed input: one input's draws never depend on another's presence.
enum Input : std::uint64_t { kSigma = 0, kOmega = 1, kInertia = 2, kMisalignment = 3, kGains = 4, kPeriod = 5 };

constexpr long long kMaxCases = 100'000'000;

double number(const toml::node& n, const std::string& where) {
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  if (n.is_floating_point() && std::isfinite(n.as_floating_point()->get())) return n.as_floating_point()->get();
  throw InputError(where + ": expected a finite number");
}

double nonnegative(const toml::node& n, const std::string& where, double below = 0.0) {
  const double v = number(n, where);
  if (!(v >= 0.0)) throw InputError(where + fmt::format(": must be >= 0, got {}", v));
  if (below > 0.0 && !(v < below)) throw InputError(where + fmt::format(": must be < {}, got {}", below, v));
  return v;
}

// A number (every axis) or an array of three.
Vec3 widths(const toml::node& n, const std::string& where) {
  if (const toml::array* a = n.as_array()) {
    if (a->size() != 3) throw InputError(where + ": expected a number or an array of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = nonnegative(*a->get(static_cast<std::size_t>(i)), where);
    return v;
  }
  return Vec3::Constant(nonnegative(n, where));
}

std::string label_of(const toml::node& n) {
  if (n.is_string()) return n.as_string()->get();
  if (n.is_integer()) return fmt::format("{}", n.as_integer()->get());
  if (n.is_floating_point()) return fmt::format("{}", n.as_floating_point()->get());
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (const toml::array* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? " " : "") + label_of(*a->get(i));
    return s + "]";
  }
  return "?";
}

// " (did you mean X?)" among a few names: the closest within two edits.
std::string nearest(const std::string& given, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, given.size() / 3 + 1);  // a third of the name may be wrong
  for (const auto& c : names) {
    const std::size_t d = edit_distance(given, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best.empty() ? "" : " (did you mean " + best + "?)";
}

Dispersion parse_dispersion(const toml::table& t, const std::string& file) {
  Dispersion d;
  static const std::vector<std::string> keys = {
      "sigma_BN0",          "sigma_BN0_sigma_deg", "omega_BN_B0_sigma_deg_s",        "omega_BN_B0_uniform_deg_s",
      "inertia_rel_sigma",  "inertia_rel_uniform", "inertia_misalignment_sigma_deg", "gains_rel_sigma",
      "gains_rel_uniform",  "control_period_s"};
  auto law = [](Law& l, Law::Kind kind, const Vec3& w, const std::string& where, const char* other) {
    if (l.active()) throw InputError(where + ": give either the normal or the uniform law, not both (" + other + ")");
    l = {kind, w};
  };
  // Sorted by line, so that a conflict names the later key.
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (const auto& [k, v] : t) entries.emplace_back(std::string(k.str()), &v);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.second->source().begin.line < b.second->source().begin.line;
  });
  for (const auto& [k, vp] : entries) {
    const toml::node& v = *vp;
    const std::string w = where(file, v, "sweep.dispersion." + k);
    if (k == "sigma_BN0") {
      if (!v.is_string() || v.as_string()->get() != "uniform")
        throw InputError(w + ": the law must be \"uniform\" (a uniformly random attitude; for a normal rotation "
                             "about the scenario's attitude use sigma_BN0_sigma_deg)");
      if (d.sigma_BN0_sigma_deg > 0.0) throw InputError(w + ": give sigma_BN0 or sigma_BN0_sigma_deg, not both");
      d.sigma_BN0_uniform = true;
    } else if (k == "sigma_BN0_sigma_deg") {
      if (d.sigma_BN0_uniform) throw InputError(w + ": give sigma_BN0 or sigma_BN0_sigma_deg, not both");
      d.sigma_BN0_sigma_deg = nonnegative(v, w);
    } else if (k == "omega_BN_B0_sigma_deg_s") {
      law(d.omega_deg_s, Law::Kind::normal, widths(v, w), w, "omega_BN_B0_uniform_deg_s");
    } else if (k == "omega_BN_B0_uniform_deg_s") {
      law(d.omega_deg_s, Law::Kind::uniform, widths(v, w), w, "omega_BN_B0_sigma_deg_s");
    } else if (k == "inertia_rel_sigma") {
      law(d.inertia_rel, Law::Kind::normal, Vec3::Constant(nonnegative(v, w)), w, "inertia_rel_uniform");
    } else if (k == "inertia_rel_uniform") {
      law(d.inertia_rel, Law::Kind::uniform, Vec3::Constant(nonnegative(v, w, 1.0)), w, "inertia_rel_sigma");
    } else if (k == "inertia_misalignment_sigma_deg") {
      d.inertia_misalignment_sigma_deg = nonnegative(v, w);
    } else if (k == "gains_rel_sigma") {
      law(d.gains_rel, Law::Kind::normal, Vec3::Constant(nonnegative(v, w)), w, "gains_rel_uniform");
    } else if (k == "gains_rel_uniform") {
      law(d.gains_rel, Law::Kind::uniform, Vec3::Constant(nonnegative(v, w, 1.0)), w, "gains_rel_sigma");
    } else if (k == "control_period_s") {
      const toml::array* a = v.as_array();
      if (a == nullptr || a->empty()) throw InputError(w + ": expected a non-empty list of periods [s] to choose from");
      for (const auto& e : *a) {
        const double p = number(e, w);
        if (!(p > 0.0)) throw InputError(w + fmt::format(": every period must be > 0, got {}", p));
        d.control_periods_s.push_back(p);
      }
    } else {
      throw InputError(w + ": unknown dispersion" + nearest(k, keys) + " (known: " + fmt::format("{}", fmt::join(keys, ", ")) + ")");
    }
  }
  return d;
}

Mat3 rotation(const Vec3& rotation_vector) {
  const double a = rotation_vector.norm();
  if (a == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(a, rotation_vector / a).toRotationMatrix();
}

Vec3 draw(const Law& l, CaseStream& r) {
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < 3; ++i)  // three draws always, so an axis's value does not depend on the others' widths
    v[i] = l.kind == Law::Kind::normal ? l.width[i] * r.normal() : l.width[i] * r.uniform(-1.0, 1.0);
  return v;
}

// Each sample's attitude of the truth run.
struct AttitudeRecorder final : SampleSink {
  std::vector<Vec3> sigma_BN;
  void begin(long long n) override { sigma_BN.reserve(static_cast<std::size_t>(n)); }
  void record(const Sample& s) override { sigma_BN.push_back(s.x.head<3>()); }
};

// The summary metrics of a run, as it goes: the pointing error where each mode interval ends and
// the largest attitude error against the truth.
struct CaseMetrics final : SampleSink {
  const std::vector<Vec3>* truth = nullptr;
  std::vector<double> ends;
  double max_err = 0.0;
  std::size_t k = 0;
  bool any = false;
  Mode mode = Mode::sun;
  double pe = 0.0;
  void record(const Sample& s) override {
    if (any && s.mode != mode) ends.push_back(pe);
    any = true;
    mode = s.mode;
    pe = s.pointing_error_deg;
    if (truth != nullptr) {
      if (k >= truth->size()) throw std::runtime_error("the truth run recorded fewer samples than the case");
      max_err = std::max(max_err, mrp_principal_angle(sub_mrp(s.x.head<3>(), (*truth)[k])));
    }
    ++k;
  }
  void finish() override {
    if (any) ends.push_back(pe);
  }
};

IntegratorConfig truth_config(Scenario s, const TruthSpec& t) {
  s.dt_s = t.dt_s.value_or(s.control_period_s / 8.0);
  s.rtol = t.rtol.value_or(1e-12);
  s.key_lines.erase("integrator.dt_s");
  s.key_lines.erase("integrator.rtol");
  return integrator_spec(s, t.integrator, "--truth");
}

double percentile(std::vector<double> v, double p) {  // nearest rank
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

std::size_t max_intervals(const std::vector<CaseResult>& rs) {
  std::size_t n = 0;
  for (const auto& r : rs) n = std::max(n, r.pointing_error_end_deg.size());
  return n;
}

}  // namespace

SweepSpec parse_sweep(const std::string& text, const std::string& name) {
  const toml::table file = parse_toml(text, name);
  const toml::node* sw = file.get("sweep");
  if (sw == nullptr) throw InputError(name + ": no [sweep] section (see marsatt sweep --example)");
  if (!sw->is_table()) throw InputError(where(name, *sw, "sweep") + ": expected a table [sweep]");
  const toml::table& sweep = *sw->as_table();  // read in place: copies of nodes lose their lines

  SweepSpec spec;
  spec.source = name;
  const toml::table* grid = nullptr;
  for (const auto& [k, v] : sweep) {
    const std::string key(k.str());
    const std::string w = where(name, v, "sweep." + key);
    if (key == "cases") {
      if (!v.is_integer() || v.as_integer()->get() < 1 || v.as_integer()->get() > kMaxCases)
        throw InputError(w + ": expected an integer from 1 to 1e8");
      spec.cases = v.as_integer()->get();
    } else if (key == "seed") {
      if (!v.is_integer() || v.as_integer()->get() < 0) throw InputError(w + ": expected an integer >= 0");
      spec.seed = static_cast<std::uint64_t>(v.as_integer()->get());
    } else if (key == "dispersion") {
      if (!v.is_table()) throw InputError(w + ": expected a table [sweep.dispersion]");
      spec.dispersion = parse_dispersion(*v.as_table(), name);
    } else if (key == "grid") {
      if (!v.is_table()) throw InputError(w + ": expected a table [sweep.grid]");
      grid = v.as_table();
    } else {
      throw InputError(w + ": unknown key" + nearest(key, {"cases", "seed", "dispersion", "grid"}));
    }
  }

  const Scenario base = scenario_from_table(file, name, "sweep");  // the scenario alone, checked first

  // The grid, in the file's order.
  std::vector<std::pair<std::string, const toml::array*>> axes;
  std::vector<long> lines;
  if (grid != nullptr) {
    const std::vector<std::string> known = scenario_keys();
    std::vector<std::tuple<long, std::string, const toml::node*>> entries;
    for (const auto& [k, v] : *grid) entries.emplace_back(static_cast<long>(v.source().begin.line), std::string(k.str()), &v);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
    for (const auto& [line, key, v] : entries) {
      const std::string w = where(name, *v, "sweep.grid.\"" + key + "\"");
      if (std::find(known.begin(), known.end(), key) == known.end())
        throw InputError(w + ": not a scenario key" + nearest(key, known) + "; keys are \"section.key\", as `marsatt scenario` prints them");
      if (key == "control.period_s" && !spec.dispersion.control_periods_s.empty())
        throw InputError(w + ": the control period is dispersed too (sweep.dispersion.control_period_s): choose one");
      const toml::array* a = v->as_array();
      if (a == nullptr) throw InputError(w + ": expected a list of values");
      if (a->empty()) throw InputError(w + ": empty list: give at least one value");
      axes.emplace_back(key, a);
      GridAxis ax{key, {}};
      for (const auto& e : *a) ax.labels.push_back(label_of(e));
      spec.grid.push_back(ax);
    }
  }
  long long n_points = 1;
  for (const auto& [key, a] : axes) {
    n_points *= static_cast<long long>(a->size());
    if (n_points * spec.cases > kMaxCases) throw InputError(name + ": the sweep has more than 1e8 cases (grid points x cases)");
  }
  for (long long p = 0; p < n_points; ++p) {
    Scenario point = base;
    std::vector<std::string> labels(axes.size());
    long long rest = p;
    for (std::size_t i = axes.size(); i-- > 0;) {  // the last key varies fastest
      const auto n = static_cast<long long>(axes[i].second->size());
      const auto j = static_cast<std::size_t>(rest % n);
      rest /= n;
      set_scenario_key(point, axes[i].first, *axes[i].second->get(j));
      labels[i] = spec.grid[i].labels[j];
    }
    try {
      check_scenario(point);
    } catch (const InputError& e) {  // the scenario alone was fine: the grid values make it invalid
      std::string values;
      for (std::size_t i = 0; i < axes.size(); ++i) values += fmt::format("{}{} = {}", i ? ", " : "", axes[i].first, labels[i]);
      throw InputError(fmt::format("{} (at grid point {}: {})", e.what(), p + 1, values));
    }
    spec.points.push_back(std::move(point));
    spec.point_labels.push_back(std::move(labels));
  }
  // Every control period to choose from must suit every grid point.
  for (double period : spec.dispersion.control_periods_s)
    for (Scenario s : spec.points) {
      s.control_period_s = period;
      s.key_lines.erase("control.period_s");
      try {
        (void)s.simulation();
        (void)s.integrator_config();
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: sweep.dispersion.control_period_s: {} s does not suit the scenario ({})",
                                     name, period, e.what()));
      }
    }
  return spec;
}

SweepSpec load_sweep(const std::string& path) { return parse_sweep(read_text_file(path, "sweep spec"), path); }

std::string example_sweep() {
  return R"(# marsatt sweep spec: a scenario (every key of `marsatt scenario`, all optional) plus [sweep].
# Run it with `marsatt sweep SPEC.toml --out cases.csv`; add `--truth erk:fehlberg8` for each
# case's attitude error against a converged reference.

[integrator]
kind = "rk4"

[sweep]
cases = 1000   # dispersed cases per grid point (case c draws the same inputs at every grid point)
seed = 1       # case c's draws depend only on (seed, c): any thread or rank count gives the same file

# Each optional; absent = the scenario's value. Normal laws take a standard deviation, uniform
# laws a half-width around the scenario's value.
[sweep.dispersion]
sigma_BN0 = "uniform"                      # uniformly random initial attitude
# sigma_BN0_sigma_deg = 10.0               # or: a normal rotation (per axis) about the scenario's
omega_BN_B0_sigma_deg_s = [0.5, 0.5, 0.5]  # normal, per axis, around the scenario's rate
# omega_BN_B0_uniform_deg_s = 0.5          # or: uniform within +-0.5 deg/s on each axis
inertia_rel_sigma = 0.05                   # each principal moment times (1 + N(0, 0.05))
# inertia_rel_uniform = 0.05               # or: times (1 + U(-0.05, 0.05))
inertia_misalignment_sigma_deg = 0.5       # principal axes turned by a normal rotation, per axis
# gains_rel_sigma = 0.1                    # K and P each times (1 + N(0, 0.1)) (or gains_rel_uniform)
# control_period_s = [0.5, 1.0]            # one of these, uniformly

# The Cartesian product of scenario keys and value lists, in this order (the last varies fastest).
[sweep.grid]
"integrator.dt_s" = [0.25, 0.5, 1.0]
)";
}

Scenario dispersed_scenario(const SweepSpec& spec, long long index) {
  const long long point = index / spec.cases;
  const auto c = static_cast<std::uint64_t>(index % spec.cases);
  const Dispersion& d = spec.dispersion;
  Scenario s = spec.points.at(static_cast<std::size_t>(point));
  auto stream = [&](Input input) { return CaseStream(spec.seed, c, input); };
  auto dispersed = [&s](const char* key) { s.key_lines.erase(key); };
  if (d.sigma_BN0_uniform) {
    s.sigma_BN0 = stream(kSigma).uniform_mrp();
    dispersed("spacecraft.sigma_BN0");
  } else if (d.sigma_BN0_sigma_deg > 0.0) {
    CaseStream r = stream(kSigma);
    Vec3 theta;
    for (int i = 0; i < 3; ++i) theta[i] = deg_to_rad(d.sigma_BN0_sigma_deg) * r.normal();
    s.sigma_BN0 = dcm_to_mrp(rotation(theta) * mrp_to_dcm(s.sigma_BN0));
    dispersed("spacecraft.sigma_BN0");
  }
  if (d.omega_deg_s.active()) {
    CaseStream r = stream(kOmega);
    s.omega_BN_B0_deg_s += draw(d.omega_deg_s, r);
    dispersed("spacecraft.omega_BN_B0_deg_s");
  }
  // The gains stay those designed for the nominal inertia (the flight software does not know the
  // dispersed one), dispersed themselves when asked.
  const bool inertia_dispersed = d.inertia_rel.active() || d.inertia_misalignment_sigma_deg > 0.0;
  if ((d.gains_rel.active() || inertia_dispersed) && s.law == "pd") {
    const PdGains g = s.simulation().resolved_gains();
    Vec3 f = Vec3::Zero();
    if (d.gains_rel.active()) {
      CaseStream r = stream(kGains);
      f = draw(d.gains_rel, r);
    }
    s.K = g.K * (1.0 + f[0]);
    s.P = g.P * (1.0 + f[1]);
    if (d.gains_rel.active()) {
      dispersed("control.K");
      dispersed("control.P");
    }
  }
  if (d.inertia_rel.active()) {
    CaseStream r = stream(kInertia);
    const Vec3 f = Vec3::Ones() + draw(d.inertia_rel, r);
    const Mat3& I = s.inertia_kg_m2;
    if (I.isDiagonal(0.0)) {
      const Vec3 moments = I.diagonal().cwiseProduct(f);
      s.inertia_kg_m2 = moments.asDiagonal();
    } else {  // the principal moments, about the principal axes
      const Mat3 I0 = I;
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(I0);
      const Mat3& V = eig.eigenvectors();
      s.inertia_kg_m2 = V * eig.eigenvalues().cwiseProduct(f).asDiagonal() * V.transpose();
      s.inertia_kg_m2 = 0.5 * (s.inertia_kg_m2 + s.inertia_kg_m2.transpose()).eval();
    }
    dispersed("spacecraft.inertia_kg_m2");
  }
  if (d.inertia_misalignment_sigma_deg > 0.0) {
    CaseStream r = stream(kMisalignment);
    Vec3 theta;
    for (int i = 0; i < 3; ++i) theta[i] = deg_to_rad(d.inertia_misalignment_sigma_deg) * r.normal();
    const Mat3 C = rotation(theta);
    s.inertia_kg_m2 = C * s.inertia_kg_m2 * C.transpose();
    s.inertia_kg_m2 = 0.5 * (s.inertia_kg_m2 + s.inertia_kg_m2.transpose()).eval();
    dispersed("spacecraft.inertia_kg_m2");
  }
  if (!d.control_periods_s.empty()) {
    CaseStream r = stream(kPeriod);
    const auto n = d.control_periods_s.size();
    s.control_period_s = d.control_periods_s[std::min(n - 1, static_cast<std::size_t>(r.uniform() * static_cast<double>(n)))];
    dispersed("control.period_s");
  }
  return s;
}

CaseResult run_case(const SweepSpec& spec, const std::optional<TruthSpec>& truth, long long index) {
  const Scenario s = dispersed_scenario(spec, index);
  const SimulationConfig cfg = s.simulation();
  const IntegratorConfig ic = s.integrator_config();
  CaseResult r;
  r.index = index;
  r.sigma_BN0 = s.sigma_BN0;
  r.omega_BN_B0_deg_s = s.omega_BN_B0_deg_s;
  r.inertia_kg_m2 = s.inertia_kg_m2;
  const PdGains g = cfg.resolved_gains();
  r.K = g.K;
  r.P = g.P;
  r.control_period_s = s.control_period_s;
  const RigidBody body(cfg.inertia_B);
  AttitudeRecorder reference;
  if (truth) {
    auto t = make_integrator(truth_config(s, *truth), body);
    (void)simulate(cfg, *t, &reference);
  }
  CaseMetrics m;
  m.truth = truth ? &reference.sigma_BN : nullptr;
  auto integ = make_integrator(ic, body);
  const SimulationResult res = simulate(cfg, *integ, &m);
  r.final_pointing_error_deg = res.last.pointing_error_deg;
  r.pointing_error_end_deg = std::move(m.ends);
  r.energy_rel_change = (res.last.T - res.first.T) / res.first.T;
  r.momentum_rel_change = (res.last.H_N.norm() - res.first.H_N.norm()) / res.first.H_N.norm();
  r.max_attitude_error_rad = truth ? m.max_err : std::nan("");
  r.rhs_evals = res.stats.rhs_evals;
  r.steps = res.stats.steps;
  return r;
}

double sweep_memory_bytes(const SweepSpec& spec) {
  // a row: the grid keys, 21 inputs and outputs, up to 8 interval ends (a mission has 5)
  const double numbers = static_cast<double>(spec.grid.size()) + 21.0 + 8.0;
  const double per_case = static_cast<double>(sizeof(CaseResult)) + 8.0 * (26.0 + 8.0) + 24.0 * numbers;
  return per_case * static_cast<double>(spec.total_cases());
}

void check_sweep_fits(const SweepSpec& spec, double memory_bytes) {
  if (memory_bytes <= 0.0)
    memory_bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  const double need = sweep_memory_bytes(spec);
  if (need > memory_bytes)
    throw InputError(fmt::format("{}: {} cases need about {:.3g} GB to hold and write their results, more than the "
                                 "{:.3g} GB of this machine: split the sweep (sweep.cases, sweep.seed, the grid) into "
                                 "several runs",
                                 spec.source, spec.total_cases(), need / 1e9, memory_bytes / 1e9));
}

void check_truth(const SweepSpec& spec, const TruthSpec& truth) {
  for (const Scenario& s : spec.points) {
    try {
      (void)truth_config(s, truth);
    } catch (const InputError& e) {
      throw InputError(std::string("--truth ") + truth.integrator + ": " + e.what());
    }
  }
}

std::vector<CaseResult> run_cases(const SweepSpec& spec, const std::optional<TruthSpec>& truth,
                                  const std::vector<long long>& indices, int threads,
                                  const std::function<void(long long)>& progress) {
  std::vector<CaseResult> out(indices.size());
  std::atomic<std::size_t> next{0};
  std::atomic<long long> done{0};
  std::atomic<bool> failed{false};
  std::mutex m;
  long long fail_index = std::numeric_limits<long long>::max();
  std::string fail_what;
  bool fail_input = false;
  std::condition_variable finished;
  int running = 0;
  auto work = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= indices.size() || failed) {
        const std::lock_guard<std::mutex> lock(m);
        if (--running == 0) finished.notify_all();
        return;
      }
      try {
        out[k] = run_case(spec, truth, indices[k]);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(m);
        if (indices[k] < fail_index) {  // the lowest failing case is reported, whatever the timing
          fail_index = indices[k];
          fail_what = e.what();
          fail_input = dynamic_cast<const InputError*>(&e) != nullptr;
        }
        failed = true;
      }
      ++done;
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(indices.size(), 1))));
  // A thread that cannot start (a memory or process limit) stops the sweep: the ones that
  // started finish their case and are joined, and the error says so (a std::thread left
  // joinable by the exception would abort the process, and a Python interpreter with it).
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  std::string start_error;
  for (int i = 0; i < n; ++i) {
    {
      const std::lock_guard<std::mutex> lock(m);
      ++running;
    }
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {
      const std::lock_guard<std::mutex> lock(m);
      if (--running == 0) finished.notify_all();
      start_error = fmt::format("sweep: thread {} of {} could not start ({}): use fewer threads", i + 1, n, e.what());
      failed = true;
      break;
    }
  }
  {  // progress every 100 ms, and no waiting past the last case
    std::unique_lock<std::mutex> lock(m);
    while (!finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return running == 0; }))
      if (progress) {
        lock.unlock();
        progress(done);
        lock.lock();
      }
  }
  for (auto& t : pool) t.join();
  if (!start_error.empty()) throw CaseError(start_error, 0, true);
  if (failed) {
    throw CaseError(fmt::format("case {} (grid point {}, case {}): {}", fail_index, fail_index / spec.cases + 1,
                                fail_index % spec.cases, fail_what),
                    fail_index, fail_input);
  }
  if (progress) progress(done);
  return out;
}

std::string sweep_csv(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth) {
  const std::size_t n_ends = max_intervals(results);
  std::string out = "grid_point,case";
  for (const auto& ax : spec.grid) out += "," + ax.key;
  out += ",sigma_BN0_1,sigma_BN0_2,sigma_BN0_3,omega_BN_B0_deg_s_1,omega_BN_B0_deg_s_2,omega_BN_B0_deg_s_3,"
         "inertia_11,inertia_22,inertia_33,inertia_12,inertia_13,inertia_23,K,P,control_period_s,"
         "final_pointing_error_deg";
  for (std::size_t i = 0; i < n_ends; ++i) out += fmt::format(",pointing_error_end_{}_deg", i + 1);
  out += ",energy_rel_change,momentum_rel_change";
  if (with_truth) out += ",max_attitude_error_rad";
  out += ",rhs_evals,steps\n";
  auto it = std::back_inserter(out);
  for (const CaseResult& r : results) {
    const long long point = r.index / spec.cases;
    fmt::format_to(it, "{},{}", point + 1, r.index % spec.cases);
    for (const auto& l : spec.point_labels[static_cast<std::size_t>(point)]) fmt::format_to(it, ",{}", l);
    for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", r.sigma_BN0[i]);
    for (int i = 0; i < 3; ++i) fmt::format_to(it, ",{}", r.omega_BN_B0_deg_s[i]);
    const Mat3& I = r.inertia_kg_m2;
    fmt::format_to(it, ",{},{},{},{},{},{}", I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    fmt::format_to(it, ",{},{},{},{}", r.K, r.P, r.control_period_s, r.final_pointing_error_deg);
    for (std::size_t i = 0; i < n_ends; ++i) {
      out += ',';
      if (i < r.pointing_error_end_deg.size()) fmt::format_to(it, "{}", r.pointing_error_end_deg[i]);
    }
    fmt::format_to(it, ",{},{}", r.energy_rel_change, r.momentum_rel_change);
    if (with_truth) fmt::format_to(it, ",{}", r.max_attitude_error_rad);
    fmt::format_to(it, ",{},{}\n", r.rhs_evals, r.steps);
  }
  return out;
}

std::string sweep_summary(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth) {
  std::string o;
  const std::size_t n_points = spec.points.size();
  for (std::size_t p = 0; p < n_points; ++p) {
    std::vector<const CaseResult*> rs;
    for (const auto& r : results)
      if (static_cast<std::size_t>(r.index / spec.cases) == p) rs.push_back(&r);
    std::string where;
    for (std::size_t i = 0; i < spec.grid.size(); ++i)
      where += fmt::format("{}{} = {}", i ? ", " : "", spec.grid[i].key, spec.point_labels[p][i]);
    o += fmt::format("grid point {}/{}{}{}: {} cases\n", p + 1, n_points, where.empty() ? "" : ": ", where, rs.size());
    o += fmt::format("  {:<42} {:>11} {:>11} {:>11} {:>11}\n", "metric", "p50", "p90", "p99", "max");
    auto row = [&](const char* name, auto get) {
      std::vector<double> v;
      for (const CaseResult* r : rs) v.push_back(get(*r));
      o += fmt::format("  {:<42} {:>11.4g} {:>11.4g} {:>11.4g} {:>11.4g}\n", name, percentile(v, 50), percentile(v, 90),
                       percentile(v, 99), percentile(v, 100));
    };
    row("final pointing error [deg]", [](const CaseResult& r) { return r.final_pointing_error_deg; });
    const std::size_t n_ends = [&] {
      std::size_t n = 0;
      for (const CaseResult* r : rs) n = std::max(n, r->pointing_error_end_deg.size());
      return n;
    }();
    for (std::size_t i = 0; i + 1 < n_ends; ++i)  // the last interval's end is the final error
      row(fmt::format("pointing error, end of interval {} [deg]", i + 1).c_str(), [i](const CaseResult& r) {
        return i < r.pointing_error_end_deg.size() ? r.pointing_error_end_deg[i] : std::nan("");
      });
    if (with_truth) row("attitude error vs truth [rad]", [](const CaseResult& r) { return r.max_attitude_error_rad; });
    row("relative energy change", [](const CaseResult& r) { return r.energy_rel_change; });
    row("relative |H| change", [](const CaseResult& r) { return r.momentum_rel_change; });
    row("RHS evaluations", [](const CaseResult& r) { return static_cast<double>(r.rhs_evals); });
    row("steps", [](const CaseResult& r) { return static_cast<double>(r.steps); });
  }
  return o;
}

void plot_sweep(const SweepSpec& spec, const std::vector<CaseResult>& results, bool with_truth,
                const std::string& png_path) {
  // One empirical distribution function per grid point: the fraction of cases at or below x.
  std::string data;
  const std::size_t n_points = spec.points.size();
  std::string plots;
  for (std::size_t p = 0; p < n_points; ++p) {
    std::vector<double> v;
    for (const auto& r : results)
      if (static_cast<std::size_t>(r.index / spec.cases) == p)
        v.push_back(std::max(with_truth ? r.max_attitude_error_rad : r.final_pointing_error_deg, 1e-18));
    std::sort(v.begin(), v.end());
    data += fmt::format("$D{} << EOD\n", p);
    for (std::size_t i = 0; i < v.size(); ++i)
      data += fmt::format("{} {}\n", v[i], static_cast<double>(i + 1) / static_cast<double>(v.size()));
    data += "EOD\n";
    std::string label;
    for (std::size_t i = 0; i < spec.grid.size(); ++i)
      label += fmt::format("{}{} = {}", i ? ", " : "", spec.grid[i].key, spec.point_labels[p][i]);
    if (label.empty()) label = "all cases";
    plots += fmt::format("{}$D{} u 1:2 w steps lw 2 t {}", p ? ", " : "", p, gnuplot_quoted(label));
  }
  const std::string script = data + fmt::format(R"(set terminal pngcairo size 1000,650 font ',10'
set output @OUT@
set title {} noenhanced
set key bottom right noenhanced
set grid
set logscale x
set format x '10^{{%L}}'
set xlabel '{}'
set ylabel 'fraction of cases at or below'
set yrange [0:1.02]
plot {}
)",
                                                gnuplot_quoted(fmt::format("{}: {} cases per grid point", spec.source, spec.cases)),
                                                with_truth ? "maximum attitude error against the truth [rad]"
                                                           : "final pointing error [deg]",
                                                plots);
  run_gnuplot(script, png_path);
}

void pack(const CaseResult& r, std::vector<double>& out) {
  out.push_back(static_cast<double>(r.index));
  for (int i = 0; i < 3; ++i) out.push_back(r.sigma_BN0[i]);
  for (int i = 0; i < 3; ++i) out.push_back(r.omega_BN_B0_deg_s[i]);
  for (int i = 0; i < 9; ++i) out.push_back(r.inertia_kg_m2(i / 3, i % 3));
  for (double v : {r.K, r.P, r.control_period_s, r.final_pointing_error_deg, r.energy_rel_change,
                   r.momentum_rel_change, r.max_attitude_error_rad, static_cast<double>(r.rhs_evals),
                   static_cast<double>(r.steps), static_cast<double>(r.pointing_error_end_deg.size())})
    out.push_back(v);
  out.insert(out.end(), r.pointing_error_end_deg.begin(), r.pointing_error_end_deg.end());
}

CaseResult unpack(const double*& p) {
  CaseResult r;
  r.index = static_cast<long long>(*p++);
  for (int i = 0; i < 3; ++i) r.sigma_BN0[i] = *p++;
  for (int i = 0; i < 3; ++i) r.omega_BN_B0_deg_s[i] = *p++;
  for (int i = 0; i < 9; ++i) r.inertia_kg_m2(i / 3, i % 3) = *p++;
  r.K = *p++;
  r.P = *p++;
  r.control_period_s = *p++;
  r.final_pointing_error_deg = *p++;
  r.energy_rel_change = *p++;
  r.momentum_rel_change = *p++;
  r.max_attitude_error_rad = *p++;
  r.rhs_evals = static_cast<long long>(*p++);
  r.steps = static_cast<long long>(*p++);
  const auto n = static_cast<std::size_t>(*p++);
  r.pointing_error_end_deg.assign(p, p + n);
  p += n;
  return r;
}

}  // namespace marsatt::app
