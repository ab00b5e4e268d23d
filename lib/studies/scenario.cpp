#include "marsatt/studies/scenario.hpp"
#include "marsatt/studies/scenario_toml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <variant>
#include <vector>

#include "marsatt/errors.hpp"

namespace marsatt::studies {

namespace {

enum class Check { any, positive, nonnegative };

using Target = std::variant<double*, std::optional<double>*, long long*, bool*, std::string*,
                            std::optional<std::string>*, Vec3*, Mat3*>;

struct Field {
  const char* key;
  Target target;
  const char* comment;
  std::vector<std::string> choices = {};
  Check check = Check::any;
};

struct Section {
  const char* name;
  const char* comment;
  std::vector<Field> fields;
};

// The one description of the file format: the loader and the dump both walk it.
std::vector<Section> bind(Scenario& s) {
  using C = Check;
  return {
      {"planet", "Mars. The orbits use their stated rates, not sqrt(mu / r^3).",
       {{"radius_km", &s.planet_radius_km, "planet radius [km]", {}, C::positive},
        {"mu_km3_s2", &s.planet_mu_km3_s2, "gravitational parameter [km^3/s^2] (used by orbit_rates = \"from_mu\")",
         {}, C::positive},
        {"orbit_rates", &s.orbit_rates,
         "stated (the course's) | from_mu (each orbit's rate sqrt(mu / r^3): a known slip) | from_mu_lmo | from_mu_gmo "
         "(only that orbit's)",
         {"stated", "from_mu", "from_mu_lmo", "from_mu_gmo"}}}},
      {"lmo", "The science spacecraft's circular orbit: 3-1-3 angles (Omega, i, theta0 + rate t).",
       {{"radius_km", &s.lmo.radius_km, "orbit radius [km]", {}, C::positive},
        {"rate_rad_s", &s.lmo.rate_rad_s, "orbit rate theta_dot [rad/s]"},
        {"raan_deg", &s.lmo.raan_deg, "right ascension of the ascending node Omega [deg]"},
        {"inclination_deg", &s.lmo.inclination_deg, "inclination i [deg]"},
        {"theta0_deg", &s.lmo.theta0_deg, "argument of latitude at t = 0 [deg]"}}},
      {"gmo", "The mother spacecraft's circular orbit, same conventions.",
       {{"radius_km", &s.gmo.radius_km, "orbit radius [km]", {}, C::positive},
        {"rate_rad_s", &s.gmo.rate_rad_s, "orbit rate theta_dot [rad/s]"},
        {"raan_deg", &s.gmo.raan_deg, "Omega [deg]"},
        {"inclination_deg", &s.gmo.inclination_deg, "i [deg]"},
        {"theta0_deg", &s.gmo.theta0_deg, "theta at t = 0 [deg]"}}},
      {"spacecraft", "Rigid body and initial state (B: body frame, N: inertial).",
       {{"inertia_kg_m2", &s.inertia_kg_m2, "inertia [I] in B [kg m^2], rows; symmetric positive definite"},
        {"sigma_BN0", &s.sigma_BN0, "initial attitude sigma_B/N (MRP)"},
        {"omega_BN_B0_deg_s", &s.omega_BN_B0_deg_s, "initial rate B_omega_B/N [deg/s]"}}},
      {"control", "PD pointing u = -K sigma_B/R - P B_omega_B/R and the mode rules.",
       {{"law", &s.law, "pd | none (torque-free) | constant (torque_Nm)", {"pd", "none", "constant"}},
        {"timing", &s.timing,
         "sampled (zero-order hold) | continuous (u inside the RHS, events located; cvode, arkode) | stagewise (u "
         "recomputed at every stage of a fixed-step integrator: a known slip)",
         {"sampled", "continuous", "stagewise"}},
        {"stage_mode", &s.stage_mode,
         "stagewise control's mode: step (decided at each step's start and held over it) | stage (decided from "
         "each stage's time, as code with the control inside f(t, x) does: a known slip)",
         {"step", "stage"}},
        {"mode", &s.mode, "auto (the mode rules) | sun | nadir | gmo", {"auto", "sun", "nadir", "gmo"}},
        {"period_s", &s.control_period_s, "control period of the zero-order hold [s]", {}, C::positive},
        {"torque_Nm", &s.torque_Nm, "body torque for law = \"constant\" [N m]"},
        {"max_decay_time_s", &s.max_decay_time_s, "gain requirement: every T_i = 2 I_i / P <= this [s]", {},
         C::positive},
        {"max_damping", &s.max_damping, "gain requirement: every zeta_i = P / sqrt(K I_i) <= this, one equal",
         {}, C::positive},
        {"K", &s.K, "explicit attitude gain [N m] (with P: overrides the requirements)", {}, C::positive},
        {"P", &s.P, "explicit rate gain [N m s]", {}, C::positive},
        {"gmo_cone_deg", &s.gmo_cone_deg, "GMO pointing when angle(r_LMO, r_GMO) < this [deg], in (0, 180)"},
        {"gmo_rate", &s.gmo_rate, "GMO-frame rate: closed_form | forward | central | backward (finite differences)",
         {"closed_form", "forward", "central", "backward"}},
        {"gmo_rate_h_s", &s.gmo_rate_h_s, "finite-difference step h [s]", {}, C::positive},
        {"gmo_rate_reading", &s.gmo_rate_reading,
         "finite differences: the rate read off [omega~] by its antisymmetric part | vee (W32, W13, W21) | upper "
         "(-W23, W13, -W12) | lower (W32, -W31, W21) | inertial (the difference left in N, -[RN]^T d[RN]/dt, its "
         "W32, W13, W21 as N components) (the last four: known slips)",
         {"antisymmetric", "vee", "upper", "lower", "inertial"}},
        {"gmo_rate_map", &s.gmo_rate_map,
         "GMO frame's rate into B with BN (the course's) | BRc (N components mapped as if Rc ones: a known slip)",
         {"BN", "BRc"}},
        {"sigma_BR", &s.sigma_BR,
         "sigma_B/R from dcm ([BN][RN]^T, the course's) | subtraction (the MRP formula, unguarded: a known slip)",
         {"dcm", "subtraction"}},
        {"segment_handoff_s", &s.segment_handoff_s,
         "0, or each mode segment started from the state this long before its start (a known slip) [s]", {},
         C::nonnegative},
        {"gain_decimals", &s.gain_decimals, "K and P rounded to this many decimals (a known slip)", {}, C::nonnegative},
        {"reference_offset_steps", &s.reference_offset_steps,
         "0, or the reference frames of this many control steps ahead (+) or behind (-): 1-based indexing into "
         "frames computed beforehand (a known slip; a whole number, at most 10)"},
        {"gmo_dr", &s.gmo_dr,
         "GMO-frame dr: gmo_minus_lmo (the course's) | lmo_minus_gmo (the report's Task 5 sign: a known slip)",
         {"gmo_minus_lmo", "lmo_minus_gmo"}}}},
      {"simulation", "Time span and recording.",
       {{"final_time_s", &s.final_time_s, "final time [s]", {}, C::positive},
        {"output_interval_s", &s.output_interval_s, "recording cadence [s] (a multiple of period_s when sampled)",
         {}, C::positive}}},
      {"integrator",
       "rk4 (the course's reference), erk (native fixed-step high-order RK), cvode or arkode (SUNDIALS,\n"
       "# error-controlled), splitting (Lie-Poisson, structure-preserving; sampled control only).",
       {{"kind", &s.integrator, "rk4 | erk | cvode | arkode | splitting", {"rk4", "erk", "cvode", "arkode", "splitting"}},
        {"dt_s", &s.dt_s, "rk4, erk and splitting step [s] (erk, splitting: must divide period_s)", {}, C::positive},
        {"switch_mrp", &s.switch_mrp, "switch sigma_B/N to the shadow set when |sigma| > 1"},
        {"switch_mrp_in_stages", &s.switch_mrp_in_stages,
         "rk4: the switch applied to each stage's state as well (a known slip)"},
        {"method", &s.method,
         "cvode: adams | bdf (default adams); erk, arkode: dopri5 | verner6 | fehlberg8 (default verner6, dopri5); "
         "splitting: lp2 | lp4 | exact (default lp2)",
         {"adams", "bdf", "dopri5", "verner6", "fehlberg8", "lp2", "lp4", "exact"}},
        {"axis_order", &s.axis_order,
         "splitting: the principal axes of the Strang composition, outermost first, by moment (min, mid, max joined "
         "by '-')"},
        {"rtol", &s.rtol, "cvode and arkode relative tolerance", {}, C::positive},
        {"atol_sigma", &s.atol_sigma, "cvode and arkode absolute tolerance of sigma (default 1e-2 rtol)", {},
         C::positive},
        {"atol_omega_rad_s", &s.atol_omega_rad_s,
         "cvode and arkode absolute tolerance of omega [rad/s] (default 1e-4 rtol)", {}, C::positive},
        {"max_steps", &s.max_steps, "cvode and arkode steps allowed between two stops", {}, C::positive},
        {"max_total_steps", &s.max_total_steps, "cvode and arkode steps allowed in the whole run (bounds the wall time)",
         {}, C::positive},
        {"max_order", &s.max_order, "cvode maximum order (0: 12 Adams, 5 BDF)", {}, C::nonnegative},
        {"max_step_s", &s.max_step_s, "cvode and arkode maximum step [s] (0: unlimited)", {}, C::nonnegative},
        {"analytic_jacobian", &s.analytic_jacobian, "bdf: analytic Jacobian (else difference quotients)"}}},
  };
}

std::string num(double v) { return fmt::format("{}", v); }

// A TOML float literal that reads back as the same double: fmt prints "1" for 1.0 and "-0" for
// -0.0, which TOML reads as integers (and -0 as +0), so those get a ".0".
std::string toml_float(double v) {
  std::string s = num(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

double read_number(const toml::node& n, const std::string& at) {
  std::optional<double> v;
  if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
  else if (n.is_floating_point()) v = n.as_floating_point()->get();
  if (!v) throw InputError(at + ": expected a number");
  if (!std::isfinite(*v)) throw InputError(at + ": must be a finite number, got " + num(*v));
  return *v;
}

namespace {

void check_value(double v, Check c, const std::string& at) {
  if (c == Check::positive && !(v > 0.0)) throw InputError(at + ": must be > 0, got " + num(v));
  if (c == Check::nonnegative && !(v >= 0.0)) throw InputError(at + ": must be >= 0, got " + num(v));
}

Vec3 read_vec3(const toml::node& n, const std::string& at) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 3) throw InputError(at + ": expected an array of 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = read_number(*a->get(static_cast<std::size_t>(i)), at);
  return v;
}

void assign(const Field& f, const toml::node& n, const std::string& at) {
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) {
          const double v = read_number(n, at);
          check_value(v, f.check, at);
          *p = v;
        } else if constexpr (std::is_same_v<T, long long>) {
          if (!n.is_integer()) throw InputError(at + ": expected an integer");
          const auto v = n.as_integer()->get();
          check_value(static_cast<double>(v), f.check, at);
          *p = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!n.is_boolean()) throw InputError(at + ": expected true or false");
          *p = n.as_boolean()->get();
        } else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, std::optional<std::string>>) {
          if (!n.is_string()) throw InputError(at + ": expected a string");
          const std::string v = n.as_string()->get();
          bool ok = f.choices.empty();
          for (const auto& c : f.choices) ok = ok || c == v;
          if (!ok) throw InputError(at + ": \"" + v + "\" is not one of " + fmt::format("{}", fmt::join(f.choices, ", ")));
          *p = v;
        } else if constexpr (std::is_same_v<T, Vec3>) {
          *p = read_vec3(n, at);
        } else {
          const toml::array* a = n.as_array();
          if (a == nullptr || a->size() != 3) throw InputError(at + ": expected 3 rows of 3 numbers");
          for (int r = 0; r < 3; ++r) p->row(r) = read_vec3(*a->get(static_cast<std::size_t>(r)), at).transpose();
        }
      },
      f.target);
}

std::string format_value(const Target& t) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) return toml_float(*p);
        else if constexpr (std::is_same_v<T, std::optional<double>>) return p->has_value() ? toml_float(**p) : "";
        else if constexpr (std::is_same_v<T, long long>) return std::to_string(*p);
        else if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return "\"" + *p + "\"";
        else if constexpr (std::is_same_v<T, std::optional<std::string>>) return p->has_value() ? "\"" + **p + "\"" : "";
        else if constexpr (std::is_same_v<T, Vec3>) return fmt::format("[{}, {}, {}]", toml_float((*p)[0]), toml_float((*p)[1]), toml_float((*p)[2]));
        else {
          std::string rows;
          for (int r = 0; r < 3; ++r)
            rows += fmt::format("{}[{}, {}, {}]", r ? ", " : "", toml_float((*p)(r, 0)), toml_float((*p)(r, 1)),
                            toml_float((*p)(r, 2)));
          return "[" + rows + "]";
        }
      },
      t);
}


// " (did you mean X?)": the same name in another section first, else the closest spelling among
// the candidates within two edits; empty when nothing is close.
std::string did_you_mean(const std::string& given, const std::vector<std::string>& candidates,
                         const std::vector<std::string>& same_name_elsewhere = {}) {
  if (!same_name_elsewhere.empty()) return " (did you mean " + same_name_elsewhere.front() + "?)";
  std::string best;
  std::size_t best_d = 3;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(given, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best.empty() ? "" : " (did you mean " + best + "?)";
}

// The scenario key that sets each library setting an InvalidSetting names.
std::string key_of_setting(const std::string& setting) {
  static const std::map<std::string, std::string> keys = {
      {"inertia_B", "spacecraft.inertia_kg_m2"},
      {"x0", "spacecraft.omega_BN_B0_deg_s"},
      {"constant_torque_B", "control.torque_Nm"},
      {"final_time_s", "simulation.final_time_s"},
      {"control_period_s", "control.period_s"},
      {"output_interval_s", "simulation.output_interval_s"},
      {"lmo", "lmo"},
      {"gmo", "gmo"},
      {"gmo_rate_h_s", "control.gmo_rate_h_s"},
      {"segment_handoff_s", "control.segment_handoff_s"},
      {"reference_offset_s", "control.reference_offset_steps"},
      {"mode_per_stage", "control.stage_mode"},
      {"sigma_BR_by_subtraction", "control.sigma_BR"},
      {"gmo_cone_deg", "control.gmo_cone_deg"},
      {"gains", "control.K"},
      {"max_decay_time_s", "control.max_decay_time_s"},
      {"max_damping", "control.max_damping"},
      {"rk4.dt_s", "integrator.dt_s"},
      {"erk.dt_s", "integrator.dt_s"},
      {"splitting.dt_s", "integrator.dt_s"},
      {"splitting.axis_order", "integrator.axis_order"},
      {"cvode.rtol", "integrator.rtol"},
      {"cvode.atol_sigma", "integrator.atol_sigma"},
      {"cvode.atol_omega", "integrator.atol_omega_rad_s"},
      {"cvode.max_steps", "integrator.max_steps"},
      {"cvode.max_total_steps", "integrator.max_total_steps"},
      {"cvode.max_order", "integrator.max_order"},
      {"cvode.max_step_s", "integrator.max_step_s"},
      {"arkode.rtol", "integrator.rtol"},
      {"arkode.atol_sigma", "integrator.atol_sigma"},
      {"arkode.atol_omega", "integrator.atol_omega_rad_s"},
      {"arkode.max_steps", "integrator.max_steps"},
      {"arkode.max_total_steps", "integrator.max_total_steps"},
      {"arkode.max_step_s", "integrator.max_step_s"},
  };
  const auto k = keys.find(setting);
  return k != keys.end() ? k->second : "scenario";
}

CircularOrbit to_orbit(const OrbitSpec& o) {
  return {o.radius_km, o.rate_rad_s, deg_to_rad(o.raan_deg), deg_to_rad(o.inclination_deg),
          deg_to_rad(o.theta0_deg)};
}

}  // namespace

std::string where(const std::string& name, const toml::node& n, const std::string& key) {
  const auto line = n.source().begin.line;
  if (name.empty()) return key;  // a value set from code (the Python module), not from a file
  return line > 0 ? fmt::format("{}:{}: {}", name, line, key) : fmt::format("{}: {}", name, key);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

// TOML allows characters beyond ASCII only inside strings and comments. Elsewhere toml++ 3.3
// (Debian 12's) tests them for whitespace and, for U+00A1 to U+0499 (and U+2C8E to U+3088, U+FB26
// to U+FF20), reaches its __builtin_unreachable (undefined behaviour; found by scripts/fuzz once
// toml++ was compiled with the sanitizers). It does the same after a backslash in a multi-line
// basic string (found by CI's fuzz run). They are refused here first, with their line.
void check_non_ascii_placement(const std::string& text, const std::string& name) {
  enum class In { value, comment, basic, literal, ml_basic, ml_literal } in = In::value;
  long line = 1;
  const auto run_of = [&](std::size_t i, char q) {  // how many q start at i
    std::size_t n = 0;
    while (i + n < text.size() && text[i + n] == q) ++n;
    return n;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (in == In::comment) in = In::value;
      continue;
    }
    switch (in) {
      case In::value:
        if (static_cast<unsigned char>(c) >= 0x80)
          throw InputError(fmt::format("{}:{}: a character beyond ASCII outside a string or a comment", name, line));
        if (c == '#') {
          in = In::comment;
        } else if (c == '"' || c == '\'') {
          const bool multi = run_of(i, c) >= 3;
          in = c == '"' ? (multi ? In::ml_basic : In::basic) : (multi ? In::ml_literal : In::literal);
          if (multi) i += 2;
        }
        break;
      case In::comment:
        break;
      case In::basic:
      case In::ml_basic:
        if (c == '\\' && in == In::ml_basic) {
          // toml++ tests what follows a backslash in a multi-line string for whitespace, up to
          // the first other character after a line-ending backslash: none may be beyond ASCII.
          std::size_t j = i + 1;
          long at = line;
          for (; j < text.size() && (text[j] == ' ' || text[j] == '\t' || text[j] == '\n' || text[j] == '\r'); ++j)
            at += text[j] == '\n';
          if (j < text.size() && static_cast<unsigned char>(text[j]) >= 0x80)
            throw InputError(fmt::format("{}:{}: a character beyond ASCII after a backslash in a multi-line string", name, at));
          if (j == i + 1) ++i;  // an escaped character (an escaped quote does not close)
        } else if (c == '\\' && i + 1 < text.size() && text[i + 1] != '\n') {
          ++i;  // an escaped character (an escaped quote does not close)
        } else if (c == '"') {
          const std::size_t n = run_of(i, '"');
          if (in == In::basic) in = In::value;
          else if (n >= 3) in = In::value, i += n - 1;  // up to two quotes before the closing three
        }
        break;
      case In::literal:
      case In::ml_literal:
        if (c == '\'') {
          const std::size_t n = run_of(i, '\'');
          if (in == In::literal) in = In::value;
          else if (n >= 3) in = In::value, i += n - 1;
        }
        break;
    }
  }
}

}  // namespace

toml::table parse_toml(const std::string& text, const std::string& name) {
  check_non_ascii_placement(text, name);
  // The check above reads the text as TOML does, but toml++ reads further in places (a bare
  // value runs to the next terminator, quotes and all: CI's and an exploratory fuzz run found
  // two). So toml++ never sees a byte beyond ASCII: each becomes '?'. Every string of a scenario
  // or a sweep spec is one of a fixed set of ASCII choices or an ASCII key, so no valid file
  // changes; an invalid one is reported with '?' in place of those characters.
  std::string ascii = text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text;  // a UTF-8 byte-order mark
  for (char& c : ascii)
    if (static_cast<unsigned char>(c) >= 0x80) c = '?';
  try {
    return toml::parse(ascii, name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", name, e.source().begin.line, e.description()));
  }
}

std::string read_text_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the " + what);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the " + what);
  return text.str();
}

std::vector<std::string> scenario_keys() {
  Scenario s;
  std::vector<std::string> keys;
  for (const Section& sec : bind(s))
    for (const Field& f : sec.fields) keys.push_back(std::string(sec.name) + "." + f.key);
  return keys;
}

Scenario parse_scenario(const std::string& text, const std::string& name) {
  return scenario_from_table(parse_toml(text, name), name);
}

Scenario scenario_from_table(const toml::table& root, const std::string& name, const std::string& skip_section) {
  Scenario s;
  s.source = name;
  const std::vector<Section> sections = bind(s);
  for (const auto& [key, node] : root) {
    const std::string skey(key.str());
    if (!skip_section.empty() && skey == skip_section) continue;
    const Section* sec = nullptr;
    for (const auto& c : sections)
      if (skey == c.name) sec = &c;
    if (sec == nullptr) {
      std::vector<std::string> names;
      for (const auto& c : sections) names.emplace_back(c.name);
      throw InputError(where(name, node, skey) + ": unknown section" + did_you_mean(skey, names));
    }
    const toml::table* tbl = node.as_table();
    if (tbl == nullptr) throw InputError(where(name, node, skey) + ": expected a table [" + skey + "]");
    for (const auto& [k, v] : *tbl) {
      const std::string fkey = skey + "." + std::string(k.str());
      const Field* field = nullptr;
      for (const auto& f : sec->fields)
        if (k.str() == f.key) field = &f;
      if (field == nullptr) {
        std::vector<std::string> keys, elsewhere;
        for (const auto& f : sec->fields) keys.emplace_back(f.key);
        for (const auto& c : sections)
          for (const auto& f : c.fields)
            if (&c != sec && k.str() == f.key) elsewhere.push_back(std::string("[") + c.name + "] " + f.key);
        throw InputError(where(name, v, fkey) + ": unknown key" + did_you_mean(std::string(k.str()), keys, elsewhere));
      }
      assign(*field, v, where(name, v, fkey));
      s.key_lines[fkey] = static_cast<long>(v.source().begin.line);
    }
  }
  check_scenario(s);
  return s;
}

void check_scenario(const Scenario& s) {
  if (s.K.has_value() != s.P.has_value())
    throw s.error(s.K ? "control.K" : "control.P", "give both explicit gains K and P, or neither");
  (void)s.simulation();  // semantic checks, with the key in the message
  (void)s.integrator_config();
}

void set_scenario_key(Scenario& s, const std::string& dotted, const toml::node& value) {
  const auto dot = dotted.find('.');
  for (const Section& sec : bind(s))
    for (const Field& f : sec.fields)
      if (dot != std::string::npos && dotted.compare(0, dot, sec.name) == 0 && dotted.substr(dot + 1) == f.key) {
        assign(f, value, where(s.source, value, dotted));
        s.key_lines[dotted] = static_cast<long>(value.source().begin.line);
        return;
      }
  throw InputError(s.source + ": " + dotted + ": not a scenario key");
}

void unset_scenario_key(Scenario& s, const std::string& dotted) {
  const auto dot = dotted.find('.');
  for (const Section& sec : bind(s))
    for (const Field& f : sec.fields)
      if (dot != std::string::npos && dotted.compare(0, dot, sec.name) == 0 && dotted.substr(dot + 1) == f.key) {
        const bool optional = std::visit(
            [](auto* p) {
              using T = std::remove_pointer_t<decltype(p)>;
              if constexpr (std::is_same_v<T, std::optional<double>> || std::is_same_v<T, std::optional<std::string>>) {
                p->reset();
                return true;
              }
              return false;
            },
            f.target);
        if (!optional) throw InputError(dotted + ": always has a value (only optional keys can be unset)");
        s.key_lines.erase(dotted);
        return;
      }
  throw InputError(dotted + ": not a scenario key");
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(read_text_file(path, "scenario file"), path);
}

std::string dump_scenario(const Scenario& scenario) {
  Scenario s = scenario;
  std::string out =
      "# marsatt scenario (TOML). Every key is optional: a missing key keeps the default shown.\n"
      "# Units are in the key names; angles in degrees where the key says _deg.\n";
  for (const Section& sec : bind(s)) {
    out += fmt::format("\n# {}\n[{}]\n", sec.comment, sec.name);
    for (const Field& f : sec.fields) {
      const std::string v = format_value(f.target);
      if (v.empty()) {
        out += fmt::format("# {} =   # {} (unset)\n", f.key, f.comment);
        continue;
      }
      out += fmt::format("{} = {}   # {}\n", f.key, v, f.comment);
    }
  }
  return out;
}

SimulationConfig Scenario::simulation() const {
  SimulationConfig c;
  c.geometry.lmo = to_orbit(lmo);
  c.geometry.gmo = to_orbit(gmo);
  c.geometry.gmo_rate = *rate_method_from_name(gmo_rate);  // one of the key's choices
  c.geometry.gmo_rate_h_s = gmo_rate_h_s;
  c.geometry.gmo_dr_reversed = gmo_dr == "lmo_minus_gmo";
  c.geometry.gmo_rate_reading = *tilde_reading_from_name(gmo_rate_reading);
  c.geometry.gmo_rate_mapped_with_BR = gmo_rate_map == "BRc";
  c.sigma_BR_by_subtraction = sigma_BR == "subtraction";
  c.segment_handoff_s = segment_handoff_s;
  c.reference_offset_s = reference_offset_steps * control_period_s;
  // each orbit's (or one orbit's) Keplerian rate instead of the stated one
  for (const auto& [which, o] : {std::pair{"lmo", &c.geometry.lmo}, std::pair{"gmo", &c.geometry.gmo}})
    if (orbit_rates == "from_mu" || orbit_rates == std::string("from_mu_") + which)
      *o = CircularOrbit(o->radius_km(), std::sqrt(planet_mu_km3_s2 / std::pow(o->radius_km(), 3)), o->raan_rad(),
                         o->inclination_rad(), o->theta0_rad());
  for (const auto& [key, o] : {std::pair{"lmo", &lmo}, std::pair{"gmo", &gmo}})
    if (!(o->radius_km > planet_radius_km))
      throw error(std::string(key) + ".radius_km", fmt::format("the orbit ({} km) must be above the planet's radius ({} km)",
                                                               num(o->radius_km), num(planet_radius_km)));
  if ((inertia_kg_m2 - inertia_kg_m2.transpose()).cwiseAbs().maxCoeff() > 1e-12 * inertia_kg_m2.cwiseAbs().maxCoeff())
    throw error("spacecraft.inertia_kg_m2", "must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_kg_m2, Eigen::EigenvaluesOnly);
  if (!(eig.eigenvalues().minCoeff() > 0.0))
    throw error("spacecraft.inertia_kg_m2",
                "must be positive definite (smallest eigenvalue " + num(eig.eigenvalues().minCoeff()) + ")");
  c.inertia_B = inertia_kg_m2;
  c.x0 = make_state(sigma_BN0, omega_BN_B0_deg_s * (kPi / 180.0));
  c.law = law == "pd" ? ControlLaw::pd : law == "none" ? ControlLaw::none : ControlLaw::constant;
  c.timing = timing == "sampled" ? ControlTiming::sampled : ControlTiming::continuous;  // stagewise: u in the RHS
  if (stage_mode == "stage" && timing != "stagewise")
    throw error("control.stage_mode", "\"stage\" applies to stagewise control (control.timing = \"stagewise\")");
  c.mode_per_stage = stage_mode == "stage";
  c.fixed_mode = mode == "auto" ? std::nullopt : mode_from_name(mode);
  c.control_period_s = control_period_s;
  c.constant_torque_B = torque_Nm;
  c.requirements = {max_decay_time_s, max_damping};
  if (K && P) c.gains = PdGains{*K, *P};
  if (!(gmo_cone_deg > 0.0 && gmo_cone_deg < 180.0))
    throw error("control.gmo_cone_deg", "must be in (0, 180), got " + num(gmo_cone_deg));
  c.rules.gmo_cone_deg = gmo_cone_deg;
  c.final_time_s = final_time_s;
  c.output_interval_s = output_interval_s;
  if (gain_decimals) {
    if (*gain_decimals != std::round(*gain_decimals) || *gain_decimals > 15)
      throw error("control.gain_decimals", "must be a whole number from 0 to 15, got " + num(*gain_decimals));
    PdGains g;
    try {
      g = c.resolved_gains();
    } catch (const InvalidSetting& e) {
      throw error(key_of_setting(e.setting()), e.what());
    }
    const double scale = std::pow(10.0, *gain_decimals);
    c.gains = PdGains{std::round(g.K * scale) / scale, std::round(g.P * scale) / scale};
    if (!(c.gains->K > 0.0 && c.gains->P > 0.0))
      throw error("control.gain_decimals", fmt::format("rounds a gain to 0 (K = {}, P = {})", num(g.K), num(g.P)));
  }
  try {
    c.validate();
  } catch (const InvalidSetting& e) {
    throw error(key_of_setting(e.setting()), e.what());
  } catch (const std::invalid_argument& e) {  // a check that names no setting
    throw error("scenario", e.what());
  }
  return c;
}

IntegratorConfig Scenario::integrator_config() const {
  IntegratorConfig c;
  c.kind = *integrator_from_name(integrator);
  if (method) {
    const std::vector<std::string> methods = integrator_methods(c.kind);
    if (methods.empty()) throw error("integrator.method", integrator + " has no method (unset integrator.method)");
    if (std::find(methods.begin(), methods.end(), *method) == methods.end())
      throw error("integrator.method", fmt::format("\"{}\" is not a method of {} ({})", *method, integrator,
                                                   fmt::join(methods, ", ")));
  }
  c.rk4.dt_s = dt_s;
  c.rk4.switch_mrp = switch_mrp;
  c.rk4.switch_in_stages = switch_mrp_in_stages;
  if (switch_mrp_in_stages && c.kind != IntegratorKind::rk4)
    throw error("integrator.switch_mrp_in_stages", "is a slip of rk4's stages (kind = \"" + integrator + "\")");
  c.erk.dt_s = dt_s;
  c.erk.switch_mrp = switch_mrp;
  if (method && c.kind == IntegratorKind::erk) c.erk.method = *erk_method_from_name(*method);
  // The settings cvode and arkode share come from the same keys.
  auto adaptive = [this](auto& a) {
    a.rtol = rtol;
    a.atol_sigma = atol_sigma;
    a.atol_omega = atol_omega_rad_s;
    a.max_steps = static_cast<long>(max_steps);
    a.max_total_steps = max_total_steps;
    a.max_step_s = max_step_s;
    a.switch_mrp = switch_mrp;
  };
  if (method && c.kind == IntegratorKind::cvode) c.cvode.method = *method_from_name(*method);
  adaptive(c.cvode);
  c.cvode.max_order = static_cast<int>(std::min<long long>(max_order, 1000));
  c.cvode.analytic_jacobian = analytic_jacobian;
  if (method && c.kind == IntegratorKind::arkode) c.arkode.method = *erk_method_from_name(*method);
  adaptive(c.arkode);
  if (method && c.kind == IntegratorKind::splitting) c.splitting.method = *splitting_method_from_name(*method);
  c.splitting.dt_s = dt_s;
  c.splitting.axis_order = axis_order;
  try {
    c.validate();
  } catch (const InvalidSetting& e) {
    throw error(key_of_setting(e.setting()), e.what());
  } catch (const std::invalid_argument& e) {  // a check that names no setting
    throw error("scenario", e.what());
  }
  const bool fixed_rk = c.kind == IntegratorKind::rk4 || c.kind == IntegratorKind::erk;
  if (!takes_continuous_law(c.kind) && timing == "continuous")
    throw error("control.timing", integrator + (fixed_rk ? " takes sampled or stagewise control (continuous control "
                                                           "locates its events: cvode or arkode)"
                                                         : " takes sampled control only"));
  if (timing == "stagewise" && !fixed_rk)
    throw error("control.timing", "stagewise control is for rk4 and erk (the torque recomputed at every stage)");
  if (is_fixed_step(c.kind) && timing == "sampled") {  // rk4 too: a longer step would be clipped at each control instant
    const double n = std::round(control_period_s / dt_s);
    if (!(n >= 1.0 && std::abs(n * dt_s - control_period_s) <= 1e-9 * control_period_s))
      throw error("integrator.dt_s", fmt::format("{} step h ({} s) must divide the control period ({} s)", integrator,
                                                 num(dt_s), num(control_period_s)));
  }
  // ~100 ns per RK4 step (~300 for erk): 1e9 steps is minutes; refuse more rather than hang.
  if (is_fixed_step(c.kind) && final_time_s / std::min(dt_s, control_period_s) > 1e9)
    throw error("integrator.dt_s", fmt::format("more than 1e9 {} steps to the final time; raise dt_s or shorten the run",
                                               integrator));
  return c;
}

IntegratorConfig integrator_spec(Scenario scenario, const std::string& spec, const std::string& option) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (!integrator_from_name(kind))
    throw InputError(fmt::format("{}: \"{}\" is not an integrator (rk4, erk, cvode, arkode, splitting)", option, kind));
  if (kind != scenario.integrator) scenario.method.reset();  // the file's method belonged to its integrator
  scenario.integrator = kind;
  if (colon != std::string::npos) scenario.method = spec.substr(colon + 1);
  try {
    return scenario.integrator_config();
  } catch (const InputError& e) {
    throw InputError(option + " " + spec + ": " + e.what());
  }
}

InputError Scenario::error(const std::string& key, const std::string& what) const {
  const auto line = key_lines.find(key);
  if (line != key_lines.end() && !source.empty())
    return InputError(fmt::format("{}:{}: {}: {}", source, line->second, key, what));
  return InputError(fmt::format("{}: {}", key, what));
}

}  // namespace marsatt::studies
