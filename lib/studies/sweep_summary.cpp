// marsatt sweep, the summary: the per-case CSV and the nearest-rank percentiles per grid point.
#include "marsatt/studies/sweep_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string_view>
#include <iterator>

#include "marsatt/studies/version.hpp"

namespace marsatt::studies {

double percentile(std::vector<double> v, double p) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

namespace {

std::size_t max_intervals(const std::vector<CaseResult>& rs) {
  std::size_t n = 0;
  for (const auto& r : rs) n = std::max(n, r.pointing_error_end_deg.size());
  return n;
}

}  // namespace

namespace {

// A word as a POSIX shell reads it back: as it is when it holds only safe characters, else in
// single quotes (a quote inside as '\'').
std::string shell_word(const std::string& w) {
  const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_./:=@%+,-").find(c) != std::string_view::npos;
  });
  if (plain) return w;
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string sweep_command(const SweepSpec& spec, const std::optional<TruthSpec>& truth, const std::string& extra) {
  std::string c = "marsatt sweep " + shell_word(spec.source);
  if (truth) {
    c += " --truth " + shell_word(truth->integrator);
    if (truth->dt_s) c += fmt::format(" --truth-dt {}", *truth->dt_s);
    if (truth->rtol) c += fmt::format(" --truth-rtol {}", *truth->rtol);
  }
  if (!extra.empty()) c += " " + extra;
  return c;
}

std::string sweep_provenance(const SweepSpec& spec, const std::optional<TruthSpec>& truth, const std::string& extra) {
  std::string h = fmt::format("# marsatt {}\n# command: {}\n# seed: {}\n# spec: {}, as read:\n", version(),
                              sweep_command(spec, truth, extra), spec.seed, spec.source);
  std::size_t start = 0;
  while (start < spec.text.size()) {
    std::size_t end = spec.text.find('\n', start);
    if (end == std::string::npos) end = spec.text.size();
    std::string line = spec.text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    h += line.empty() ? "#\n" : "#   " + line + "\n";
    start = end + 1;
  }
  return h;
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

}  // namespace marsatt::studies
