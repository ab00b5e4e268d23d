// marsatt sweep, the spec and its laws: [sweep] read and checked, the grid expanded, and each
// case's dispersed scenario drawn from its own counter-based streams.
#include "marsatt/studies/sweep_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "marsatt/dynamics.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/random.hpp"
#include "marsatt/studies/scenario_toml.hpp"

namespace marsatt::studies {

namespace {

// The stream of each dispersed input: one input's draws never depend on another's presence.
enum Input : std::uint64_t { kSigma = 0, kOmega = 1, kInertia = 2, kMisalignment = 3, kGains = 4, kPeriod = 5 };

constexpr long long kMaxCases = 100'000'000;

double nonnegative(const toml::node& n, const std::string& where, double below = 0.0) {
  const double v = read_number(n, where);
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
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i) s += ' ';
      s += label_of(*a->get(i));
    }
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
        const double p = read_number(e, w);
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

}  // namespace

SweepSpec parse_sweep(const std::string& text, const std::string& name) {
  const toml::table file = parse_toml(text, name);
  const toml::node* sw = file.get("sweep");
  if (sw == nullptr) throw InputError(name + ": no [sweep] section (see marsatt sweep --example)");
  if (!sw->is_table()) throw InputError(where(name, *sw, "sweep") + ": expected a table [sweep]");
  const toml::table& sweep = *sw->as_table();  // read in place: copies of nodes lose their lines

  SweepSpec spec;
  spec.source = name;
  spec.text = text;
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
  // Dispersed gains are the drawn ones: control.gain_decimals (a slip) would round them again, to a
  // few values, and a LinCov would be compared with a Monte Carlo of other inputs than the ones it
  // linearises.
  if (spec.dispersion.gains_rel.active())
    for (std::size_t p = 0; p < spec.points.size(); ++p)
      if (spec.points[p].gain_decimals && spec.points[p].law == "pd")
        throw InputError(fmt::format(
            "{}: sweep.dispersion.gains_rel_{}: control.gain_decimals = {} would round the dispersed gains again (to a "
            "few values){}; drop one of the two",
            name, spec.dispersion.gains_rel.kind == Law::Kind::uniform ? "uniform" : "sigma", *spec.points[p].gain_decimals,
            spec.points.size() > 1 ? fmt::format(" at grid point {}", p + 1) : ""));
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

long long case_index(const SweepSpec& spec, const std::string& text) {
  auto whole = [&](const std::string& t, long long& v) {
    if (t.empty() || t.size() > 18 || !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    v = std::stoll(t);
    return true;
  };
  const std::size_t colon = text.find(':');
  long long g = 0, c = 0;
  if (colon == std::string::npos) {
    if (!whole(text, c))
      throw InputError("--case: expected a case number I or grid point and case G:C, got '" + text + "'");
    if (c >= spec.total_cases())
      throw InputError(fmt::format("--case: {} is beyond the sweep's {} cases (0 to {})", c, spec.total_cases(),
                                   spec.total_cases() - 1));
    return c;
  }
  if (!whole(text.substr(0, colon), g) || !whole(text.substr(colon + 1), c))
    throw InputError("--case: expected a case number I or grid point and case G:C, got '" + text + "'");
  if (g < 1 || g > static_cast<long long>(spec.points.size()))
    throw InputError(fmt::format("--case: grid point {} is not one of the sweep's 1 to {}", g, spec.points.size()));
  if (c >= spec.cases)
    throw InputError(fmt::format("--case: case {} is beyond the {} cases of a grid point (0 to {})", c, spec.cases,
                                 spec.cases - 1));
  return (g - 1) * spec.cases + c;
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
    } else {  // the principal moments, about the principal axes, in the body axes' order
      const PrincipalAxes axes = principal_axes(I);
      const Mat3& V = axes.axes_B;
      s.inertia_kg_m2 = V * axes.moments.cwiseProduct(f).asDiagonal() * V.transpose();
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

}  // namespace marsatt::studies
