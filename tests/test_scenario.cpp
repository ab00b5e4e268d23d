// Scenario files: the dump loads back to the same run; bad input names the key and the line.
#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <set>

#include "helpers.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/studies/scenario.hpp"
#include "marsatt/studies/validate.hpp"

using namespace marsatt;
using namespace marsatt::studies;

TEST_CASE("the dumped default scenario loads back to the same configuration", "[scenario]") {
  const Scenario def;
  const Scenario back = parse_scenario(dump_scenario(def), "dump.toml");
  const SimulationConfig a = def.simulation(), b = back.simulation();
  CHECK(a.x0 == b.x0);
  CHECK(a.inertia_B == b.inertia_B);
  CHECK(a.geometry.lmo.theta0_rad() == b.geometry.lmo.theta0_rad());
  CHECK(a.geometry.gmo.rate_rad_s() == b.geometry.gmo.rate_rad_s());
  CHECK(a.final_time_s == b.final_time_s);
  CHECK(dump_scenario(back) == dump_scenario(def));
  // and it equals the library's capstone defaults
  const SimulationConfig lib;
  CHECK(a.x0 == lib.x0);
  CHECK(a.geometry.lmo.raan_rad() == lib.geometry.lmo.raan_rad());
}

TEST_CASE("dump -> load keeps every double bit for bit, -0.0 and integral values included", "[scenario]") {
  // Found by the fuzzer: -0e4 dumped as "-0", which TOML reads as the integer 0, so the reloaded
  // scenario dumped differently (and a run could print +0 where the file said -0).
  Scenario s;
  s.omega_BN_B0_deg_s = Vec3(1e5, -0.0, 2e4);
  s.sigma_BN0 = Vec3(0.5, -0.0, 1.0);
  s.final_time_s = 100.0;
  const std::string dumped = dump_scenario(s);
  const Scenario back = parse_scenario(dumped, "dump.toml");
  CHECK(std::signbit(back.omega_BN_B0_deg_s[1]));
  CHECK(std::signbit(back.sigma_BN0[1]));
  CHECK(back.omega_BN_B0_deg_s == s.omega_BN_B0_deg_s);
  CHECK(dump_scenario(back) == dumped);
}

TEST_CASE("a partial scenario overrides only its keys", "[scenario]") {
  const Scenario s = parse_scenario("[simulation]\nfinal_time_s = 100\n[integrator]\nkind = \"cvode\"\nrtol = 1e-9\n", "p.toml");
  CHECK(s.final_time_s == 100.0);
  CHECK(s.integrator == "cvode");
  CHECK(s.rtol == 1e-9);
  CHECK(s.dt_s == 1.0);
}

TEST_CASE("bad scenario input: one line naming the key and the line", "[scenario][errors]") {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"[control]\ngainz = 1\n", "x.toml:2: control.gainz: unknown key"},
      {"[contrl]\nK = 1\n", "x.toml:1: contrl: unknown section (did you mean control?)"},
      {"[simulation]\ndt_s = 0.5\n", "x.toml:2: simulation.dt_s: unknown key (did you mean [integrator] dt_s?)"},
      {"[integrator]\nrtoll = 1e-9\n", "x.toml:2: integrator.rtoll: unknown key (did you mean rtol?)"},
      {"[simulation]\nfinal_time_s = \"long\"\n", "x.toml:2: simulation.final_time_s: expected a number"},
      {"[simulation]\nfinal_time_s = nan\n", "simulation.final_time_s: must be a finite number"},
      {"[simulation]\nfinal_time_s = inf\n", "simulation.final_time_s: must be a finite number"},
      {"[simulation]\nfinal_time_s = -5.0\n", "x.toml:2: simulation.final_time_s: must be > 0"},
      {"[integrator]\ndt_s = 0\n", "integrator.dt_s: must be > 0"},
      {"[control]\ngmo_cone_deg = 200\n", "x.toml:2: control.gmo_cone_deg: must be in (0, 180)"},
      {"[control]\nmode = \"moon\"\n", "control.mode: \"moon\" is not one of auto, sun, nadir, gmo"},
      {"[spacecraft]\ninertia_kg_m2 = [[10,1,0],[0,5,0],[0,0,7.5]]\n", "x.toml:2: spacecraft.inertia_kg_m2: must be symmetric"},
      {"[spacecraft]\ninertia_kg_m2 = [[10,0,0],[0,-5,0],[0,0,7.5]]\n", "x.toml:2: spacecraft.inertia_kg_m2: must be positive definite"},
      {"[spacecraft]\ninertia_kg_m2 = [[1e-12,0,0],[0,5,0],[0,0,7.5]]\n", "x.toml:2: spacecraft.inertia_kg_m2: inertia is nearly singular"},
      {"[spacecraft]\nsigma_BN0 = [1, 2]\n", "spacecraft.sigma_BN0: expected an array of 3 numbers"},
      {"[integrator]\nswitch_mrp = 1\n", "integrator.switch_mrp: expected true or false"},
      {"[integrator]\nmax_steps = 1.5\n", "integrator.max_steps: expected an integer"},
      {"[control]\nK = 0.1\n", "x.toml:2: control.K: give both explicit gains K and P, or neither"},
      {"[lmo]\nradius_km = 3000\n", "x.toml:2: lmo.radius_km: the orbit"},
      {"[simulation]\noutput_interval_s = 1.5\n", "x.toml:2: simulation.output_interval_s: output interval (1.5 s) must be a whole multiple of the control period (1 s)"},
      {"[control]\nperiod_s = 0.3\n", "simulation.output_interval_s: output interval (1 s) must be a whole multiple of the control period (0.3 s)"},
      {"[simulation]\nfinal_time_s = 1e30\n", "x.toml:2: simulation.final_time_s: final time / control period exceeds 1e8"},
      {"[integrator]\nkind = \"cvode\"\nmax_order = 20\n", "x.toml:3: integrator.max_order: cvode max_order must be in 1..12"},
      {"[integrator]\nkind = \"cvode\"\nrtol = 1e-20\n", "x.toml:3: integrator.rtol: cvode rtol must be >= 1e-14"},
      {"[integrator]\ndt_s = 1e-300\n", "x.toml:2: integrator.dt_s: more than 1e9 rk4 steps"},
      // the slips' keys (validate's diagnosis)
      {"[control]\ngain_decimals = 2.5\n", "x.toml:2: control.gain_decimals: must be a whole number from 0 to 15, got 2.5"},
      {"[control]\ngain_decimals = 0\n", "x.toml:2: control.gain_decimals: rounds a gain to 0"},
      {"[control]\nsegment_handoff_s = 2.0\n", "x.toml:2: control.segment_handoff_s: the segment hand-off must be 0 (off) or in (0, control period]"},
      {"[control]\nsegment_handoff_s = -1.0\n", "x.toml:2: control.segment_handoff_s: must be >= 0"},
      {"[control]\nsigma_BR = \"subtraction\"\ntiming = \"stagewise\"\n", "control.sigma_BR: the segment hand-off and sigma_BR by subtraction are slips of sampled control"},
      {"[control]\ngmo_rate_reading = \"diagonal\"\n", "control.gmo_rate_reading: \"diagonal\" is not one of antisymmetric, vee, upper, lower"},
      {"[integrator]\nkind = \"erk\"\nswitch_mrp_in_stages = true\n", "integrator.switch_mrp_in_stages: is a slip of rk4's stages (kind = \"erk\")"},
      {"simulation = 3\n", "x.toml:1: simulation: expected a table"},
      {"[simulation\n", "x.toml:1:"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    CHECK_THROWS_WITH(parse_scenario(c.text, "x.toml"), Catch::Contains(c.expect));
  }
  CHECK_THROWS_WITH(load_scenario("/nonexistent/s.toml"), Catch::Contains("cannot read"));
}

TEST_CASE("characters beyond ASCII: in strings and comments they load, elsewhere one line names it", "[scenario][errors]") {
  // TOML 1.0 allows them only in strings and comments (bare keys are A-Za-z0-9_-). toml++ 3.3
  // reaches undefined behaviour on U+00A1..U+0499 elsewhere (scripts/fuzz's finding
  // tests/data/fuzz/non-ascii-bare-key.toml): marsatt refuses them before toml++ looks.
  const Scenario ok = parse_scenario(
      "# orbite basse de Mars: période \u2248 2 h\n"
      "[integrator]\n"
      "kind = \"rk4\" # pas fixe, sûr\n"
      "[simulation]\n"
      "final_time_s = 100.0  # '''\u00e9''' \"\u00e9\"\n",
      "ok.toml");
  CHECK(ok.final_time_s == 100.0);
  // in every kind of string: basic (with an escaped quote), literal, multi-line (with quotes
  // just before the closing three): the unknown key is reported, not the characters
  for (const char* value : {"\"caf\u00e9 \\\" \u00e9\"", "'caf\u00e9'", "\"\"\"caf\u00e9\n\u00e9\"\"\"\"\"",
                            "'''caf\u00e9\n\u00e9'''''"}) {
    INFO(value);
    CHECK_THROWS_WITH(parse_scenario(std::string("[integrator]\nnote = ") + value + "\nkind = \"rk4\"\n", "s.toml"),
                      Catch::Contains("integrator.note") && !Catch::Contains("beyond ASCII"));
  }
  // outside them: the line, whatever toml++ would have done with it
  CHECK_THROWS_WITH(parse_scenario("[spacecraft]\nin\u00e9rtia = 1\n", "bad.toml"),
                    "bad.toml:2: a character beyond ASCII outside a string or a comment");
  CHECK_THROWS_WITH(parse_scenario("[simulation]\nfinal_time_s = 1.0\nt\u0490 = 2\n", "bad.toml"),
                    "bad.toml:3: a character beyond ASCII outside a string or a comment");
  CHECK_THROWS_WITH(parse_scenario("x = \"\"\"a\n\"\"\" \u00e9\n", "bad.toml"),
                    "bad.toml:2: a character beyond ASCII outside a string or a comment");
  // after a backslash in a multi-line basic string toml++ tests for whitespace, up to the first
  // other character after a line-ending backslash (CI's fuzz finding
  // tests/data/fuzz/non-ascii-after-backslash.toml): escaped, after spaces, on the next line
  for (const char* value : {"\"\"\"\\\u00e9\"\"\"", "\"\"\"\\ \u00e9\"\"\"", "\"\"\"\\\n\n  \u00e9\"\"\""}) {
    INFO(value);
    const int line = std::string(value).find('\n') == std::string::npos ? 2 : 4;
    CHECK_THROWS_WITH(parse_scenario(std::string("[integrator]\nnote = ") + value + "\n", "bad.toml"),
                      fmt::format("bad.toml:{}: a character beyond ASCII after a backslash in a multi-line string", line));
  }
  // toml++ sees none of them: each byte beyond ASCII reaches it as '?' (every valid string is
  // ASCII), so an invalid value shows '?' where they were (exploratory fuzz finding
  // tests/data/fuzz/non-ascii-in-a-bare-value.toml: a bare value read by toml++ through a quote)
  CHECK_THROWS_WITH(parse_scenario("[control]\nlaw = \"pd\u00e9\"\n", "bad.toml"),
                    Catch::Contains("\"pd??\" is not one of pd, none, constant"));
  // once a character of their own follows, it loads as before
  CHECK_THROWS_WITH(parse_scenario("[integrator]\nnote = \"\"\"\\\n  caf\u00e9 \\\\\u00e9\"\"\"\nkind = \"rk4\"\n", "s.toml"),
                    Catch::Contains("integrator.note") && !Catch::Contains("beyond ASCII"));
}

// validate's slips are one table (lib/studies/diagnosis.cpp): each name makes a scenario of its
// own from the course's, and prints its parameter as the reports read it.
TEST_CASE("each known slip makes its own scenario and prints its parameter", "[validate]") {
  std::vector<std::string> names = studies::variant_names();
  names.push_back("no-mrp-switch");  // found from the MRP sets, not searched
  CHECK(names.size() == 32);
  std::set<std::string> made;
  const std::string course = studies::dump_scenario(studies::Scenario{});
  for (const std::string& name : names) {
    INFO(name);
    // a parameter for each slip that takes one: h, dt or the hand-off 0.5 s; 4 decimals
    // and a radius of 1000.5 km
    // and an offset of 2 steps; a rate of 1e-4 rad/s; 0.5 for the other constants as written (an
    // angle in degrees, a gain, a principal inertia)
    const double p = name == "gains-rounded"                           ? 4.0
                     : name == "lmo-radius" || name == "gmo-radius"    ? 1000.5
                     : name == "reference-offset"                      ? 2.0
                     : name == "lmo-rate" || name == "gmo-rate"        ? 1e-4
                                                                       : 0.5;
    const std::string text = studies::dump_scenario(studies::with_variant(studies::Scenario{}, name, p));
    CHECK(text != course);
    CHECK(made.insert(text).second);  // no two slips make the same scenario
  }
  CHECK_THROWS_WITH(studies::with_variant(studies::Scenario{}, "mrp-shadow", 0.0), "mrp-shadow: not a variant");
  using studies::Slip;
  CHECK(Slip{"gmo-backward-fd", 0.01, "vee", false}.detail() == "h = 0.01 s, vee reading");
  CHECK(Slip{"gmo-forward-fd", 1.0, "antisymmetric", false}.detail() == "h = 1 s");
  CHECK(Slip{"gmo-central-fd", 2.1e-6, "", true}.detail() == "h ~ 2e-06 s, roundoff");
  CHECK(Slip{"rk4-step", 0.125, "", false}.detail() == "dt = 0.125 s");
  CHECK(Slip{"segment-handoff", 0.5, "", false}.detail() == "lead = 0.5 s");  // the state that much before the switch
  CHECK(Slip{"gains-rounded", 4.0, "", false}.detail() == "decimals = 4");
  CHECK(Slip{"rk4-step", 1.0 / 6.0, "", true}.detail() == "dt <= 0.167 s; every finer step fits as well, below what their data resolves");
  CHECK(Slip{"gmo-radius", 20424.29, "", false}.detail() == "r = 20424.29 km");
  CHECK(Slip{"lmo-radius", 3796.2, "", false}.detail() == "r = 3796.2 km");
  CHECK(Slip{"reference-offset", 1.0, "", false}.detail() == "+1 step");
  CHECK(Slip{"reference-offset", -2.0, "", false}.detail() == "-2 steps");
  // the offset is whole control periods: 2 steps of the course's 1 s
  CHECK(studies::with_variant(studies::Scenario{}, "reference-offset", 2.0).simulation().reference_offset_s == 2.0);
  // each radius slip moves its own orbit's radius to the parameter, nothing else
  CHECK(studies::with_variant(studies::Scenario{}, "gmo-radius", 20424.29).gmo.radius_km == 20424.29);
  CHECK(studies::with_variant(studies::Scenario{}, "lmo-radius", 3796.2).lmo.radius_km == 3796.2);
  // each rate as written moves its own orbit's stated rate, nothing else (issue 40.5)
  CHECK(Slip{"gmo-rate", 7.09e-5, "", false}.detail() == "rate = 7.09e-05 rad/s");
  CHECK(Slip{"lmo-rate", 0.000884796, "", false}.detail() == "rate = 0.000884796 rad/s");
  const studies::Scenario gmo_rate = studies::with_variant(studies::Scenario{}, "gmo-rate", 7.09e-5);
  CHECK(gmo_rate.gmo.rate_rad_s == 7.09e-5);
  CHECK(gmo_rate.lmo.rate_rad_s == studies::Scenario{}.lmo.rate_rad_s);
  CHECK(studies::with_variant(studies::Scenario{}, "lmo-rate", 0.000884796).lmo.rate_rad_s == 0.000884796);
  // the phases a rate is told from (never searched): theta0 moved by the parameter, in degrees
  CHECK(studies::with_variant(studies::Scenario{}, "gmo-phase", -6e-5).gmo.theta0_deg == 250.0 - 6e-5);
  CHECK(studies::with_variant(studies::Scenario{}, "lmo-phase", 0.5).lmo.theta0_deg == 60.5);
  CHECK(Slip{"gmo-phase", -6.3e-5, "", false}.detail() == "theta0 -6.3e-05 deg");
  CHECK(Slip{"mu-rates", std::nullopt, "", false}.detail().empty());
  // each constant as written (issue 40.5) moves that constant and nothing else, and prints as
  // "symbol = value unit"
  const studies::Scenario c;
  CHECK(studies::with_variant(c, "lmo-raan", 21.0).lmo.raan_deg == 21.0);
  CHECK(studies::with_variant(c, "lmo-inclination", 30.1).lmo.inclination_deg == 30.1);
  CHECK(studies::with_variant(c, "lmo-theta0", 60.5).lmo.theta0_deg == 60.5);
  CHECK(studies::with_variant(c, "gmo-inclination", 0.1).gmo.inclination_deg == 0.1);
  CHECK(studies::with_variant(c, "gmo-theta0", 255.0).gmo.theta0_deg == 255.0);
  CHECK(studies::with_variant(c, "gmo-theta0", 255.0).gmo.raan_deg == c.gmo.raan_deg);
  CHECK(studies::with_variant(c, "lmo-theta0", 60.5).lmo.raan_deg == c.lmo.raan_deg);
  for (int k = 0; k < 3; ++k) {
    const std::string name = "inertia-" + std::to_string(11 * (k + 1));
    INFO(name);
    Mat3 want = c.inertia_kg_m2;
    want(k, k) = 7.6;
    CHECK(studies::with_variant(c, name, 7.6).inertia_kg_m2 == want);
  }
  // K written: P the course's, 2 I_max / T_max = 2 * 10 / 120; P written: K as the course derives
  // it from P, P^2 / (zeta_max^2 I_min) = P^2 / 5
  const studies::Scenario k_written = studies::with_variant(c, "gain-k", 0.00556);
  CHECK(*k_written.K == 0.00556);
  CHECK(*k_written.P == Approx(20.0 / 120.0).epsilon(1e-15));
  const studies::Scenario p_written = studies::with_variant(c, "gain-p", 0.1667);
  CHECK(*p_written.P == 0.1667);
  CHECK(*p_written.K == Approx(0.1667 * 0.1667 / 5.0).epsilon(1e-15));
  // both written: each as written, in either order
  for (const auto& order : {std::vector<std::string>{"gain-k", "gain-p"}, std::vector<std::string>{"gain-p", "gain-k"}}) {
    std::vector<Slip> both;
    for (const std::string& n : order) both.push_back(Slip{n, n == "gain-k" ? 0.0056 : 0.167, "", false});
    const studies::Scenario s = studies::with_slips(c, both);
    CHECK(*s.K == 0.0056);
    CHECK(*s.P == 0.167);
  }
  CHECK(Slip{"lmo-raan", 21.0, "", false}.detail() == "Omega = 21 deg");
  CHECK(Slip{"lmo-inclination", 30.1, "", false}.detail() == "i = 30.1 deg");
  CHECK(Slip{"gmo-theta0", 250.1, "", false}.detail() == "theta0 = 250.1 deg");
  CHECK(Slip{"gain-k", 0.00556, "", false}.detail() == "K = 0.00556 N m");
  CHECK(Slip{"gain-p", 0.1667, "", false}.detail() == "P = 0.1667 N m s");
  CHECK(Slip{"inertia-33", 7.6, "", false}.detail() == "I33 = 7.6 kg m^2");
  // the control period (issue 32.9): the torque held over it, RK4 at it where their step does not
  // divide it (the course's dt = 1 s), their step kept where it does (0.05 s in 0.1 s)
  CHECK(Slip{"control-period", 0.1, "", false}.detail() == "period = 0.1 s");
  const studies::Scenario at_period = studies::with_variant(studies::Scenario{}, "control-period", 0.1);
  CHECK(at_period.control_period_s == 0.1);
  CHECK(at_period.dt_s == 0.1);
  studies::Scenario finer;
  finer.dt_s = 0.05;
  CHECK(studies::with_variant(finer, "control-period", 0.1).dt_s == 0.05);
  CHECK(studies::with_variant(finer, "control-period", 0.125).dt_s == 0.125);  // 0.05 does not divide 0.125
}

TEST_CASE("a stated constant's written values: a last digit changed, dropped or added, or rounded or cut short where it has none", "[validate]") {
  const auto values = [](double r0) {
    std::set<double> out;
    for (const auto& [decimals, x] : studies::written_values(r0)) {
      out.insert(x);
      // each with its decimals: x printed with them is x
      CHECK(std::stod(fmt::format("{:.{}f}", x, std::max(decimals, 0))) == x);
    }
    return out;
  };
  // 7.5 (one decimal): changed 7.0 .. 7.9, dropped (rounded) 8, added 7.51 .. 7.59; 19 values
  const std::set<double> i33 = values(7.5);
  CHECK(i33.size() == 19);
  for (double x : {7.0, 7.4, 7.6, 7.9, 8.0, 7.51, 7.55, 7.59}) CHECK(i33.count(x) == 1);
  for (double x : {7.5, 7.62, 6.9, 7.45}) CHECK(i33.count(x) == 0);  // r0 itself; two digits changed
  // 250 (no decimals): changed 251 .. 259, added 250.1 .. 250.9; never 249.99994 nor 249
  const std::set<double> th0 = values(250.0);
  CHECK(th0.size() == 18);
  for (double x : {255.0, 259.0, 250.1, 250.9}) CHECK(th0.count(x) == 1);
  for (double x : {249.0, 249.99994, 250.01}) CHECK(th0.count(x) == 0);
  // 0 (the GMO's inclination): 1 .. 9 and 0.1 .. 0.9
  const std::set<double> inc = values(0.0);
  CHECK(inc.size() == 18);
  CHECK((inc.count(1.0) == 1 && inc.count(0.1) == 1 && inc.count(9.0) == 1));
  // 20424.2: its last digit changed (20424.0 .. 20424.9), dropped (20424), added (20424.21 ..)
  const std::set<double> r = values(20424.2);
  for (double x : {20424.0, 20424.3, 20424.29, 20424.21}) CHECK(r.count(x) == 1);
  CHECK(r.count(20424.2897) == 0);
  // 1/180 and 1/6 have no last digit: rounded and cut short to 1 .. 9 significant digits
  const std::set<double> k = values(1.0 / 180.0);
  for (double x : {0.006, 0.005, 0.0056, 0.0055, 0.00556, 0.00555, 0.005556, 0.005555, 0.0055556, 0.0055555}) CHECK(k.count(x) == 1);
  CHECK(k.count(0.00557) == 0);  // a digit changed is no writing of 1/180
  const std::set<double> p = values(1.0 / 6.0);
  for (double x : {0.2, 0.1, 0.17, 0.16, 0.167, 0.166, 0.1667, 0.1666}) CHECK(p.count(x) == 1);
  CHECK((p.count(1.0 / 6.0) == 0 && p.count(0.16667) == 1 && p.count(0.16666) == 1));
}
