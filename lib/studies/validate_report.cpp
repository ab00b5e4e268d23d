// marsatt validate, the report: the verdict in words, and the JSON, text and per-sample CSV that
// the command line and the web page show.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "marsatt/studies/validate.hpp"

namespace marsatt::studies {

namespace {

std::string g(double v) { return fmt::format("{:.2g}", v); }

}  // namespace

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

}  // namespace marsatt::studies
