// The application layer against independent numbers: `tasks` against the published answers
// (capstone spec), each CSV column against its definition written out here, and the scenario
// file's keys mapped field by field.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "helpers.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/sinks.hpp"
#include "marsatt/studies/defects.hpp"
#include "marsatt/studies/trajectory.hpp"
#include "output.hpp"
#include "marsatt/studies/scenario.hpp"
#include "marsatt/studies/tasks.hpp"

using namespace marsatt;
using namespace marsatt::app;
using marsatt::test::max_abs_diff;

namespace {

Vec3 v3(const nlohmann::ordered_json& j) { return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>()); }
Mat3 m3(const nlohmann::ordered_json& j) {
  Mat3 m;
  for (int r = 0; r < 3; ++r) m.row(r) = v3(j[r]).transpose();
  return m;
}

}  // namespace

TEST_CASE("tasks: Tasks 1-7 against the published answers", "[app][published]") {
  const auto j = compute_tasks(Scenario{});
  // The spec gives 12 significant digits, and six solutions agree to ~1e-9: positions to
  // 1e-6 km (1e-10 relative), everything else to 1e-9 relative or 1e-12 absolute.
  CHECK(max_abs_diff(v3(j["task1"]["r_LMO_N_450"]), Vec3(-669.285544053, 3227.49815465, 1883.18109548)) < 1e-6);
  CHECK(max_abs_diff(v3(j["task1"]["v_LMO_N_450"]), Vec3(-3.25596543774, -0.797787140374, 0.210115705222)) < 1e-9);
  CHECK(max_abs_diff(v3(j["task1"]["r_GMO_N_1150"]), Vec3(-5399.1494993, -19697.6427606, 0)) < 1e-6);
  CHECK(max_abs_diff(v3(j["task1"]["v_GMO_N_1150"]), Vec3(1.39656878102, -0.382801319245, 0)) < 1e-9);
  Mat3 HN300;
  HN300 << -0.046477483694, 0.874147914363, 0.483430726499, -0.984172443680, -0.122922204766, 0.127650823249,
      0.171010071663, -0.469846310393, 0.866025403784;
  CHECK(max_abs_diff(m3(j["task2"]["HN_300"]), HN300) < 1e-11);
  CHECK(max_abs_diff(m3(j["task3"]["RsN"]), test::published::RsN()) == 0.0);
  CHECK(max_abs_diff(m3(j["task4"]["RnN_330"]), test::published::RnN_330()) < 1e-11);
  CHECK(max_abs_diff(v3(j["task4"]["omega_RnN_N_330"]), Vec3(1.51309198377e-4, -4.15718605897e-4, 7.66256679192e-4)) <
        1e-14);
  CHECK(max_abs_diff(m3(j["task5"]["RcN_330"]), test::published::RcN_330()) < 1e-11);
  // the published GMO rate agrees with the closed form to ~1e-9 relative (2.1e-13 of 1.9e-4:
  // the solutions differ in how they take the rate), so 5e-13
  CHECK(max_abs_diff(v3(j["task5"]["omega_RcN_N_330"]), Vec3(1.97829209179e-5, -5.46542216094e-6, 1.91300087444e-4)) <
        5e-13);
  struct T6 {
    const char* mode;
    Vec3 sigma, omega;
  };
  for (const T6& t : {T6{"sun", {-0.775420766459, -0.473868246169, 0.0430789314699},
                         {0.0174532925199, 0.0305432619099, -0.0383972435439}},
                      T6{"nadir", {0.262265229608, 0.554704565768, 0.039424050983},
                         {0.0168488320134, 0.0309287885602, -0.0389157630026}},
                      T6{"gmo", {0.0169719805587, -0.382802752844, 0.207613099166},
                         {0.0172970887217, 0.0306574428901, -0.0384368699169}}}) {
    INFO(t.mode);
    CHECK(max_abs_diff(v3(j["task6"][t.mode]["sigma_BR"]), t.sigma) < 1e-11);
    CHECK(max_abs_diff(v3(j["task6"][t.mode]["omega_BR_B"]), t.omega) < 1e-12);
  }
  CHECK(max_abs_diff(v3(j["task7"]["H_B_500"]), Vec3(0.137897204388, 0.132662050721, -0.316387811132)) < 1e-11);
  CHECK(j["task7"]["T_500"].get<double>() == Approx(0.00938412038792359).epsilon(1e-10));
  CHECK(max_abs_diff(v3(j["task7"]["sigma_BN_500"]), Vec3(0.137659318517, 0.560270243755, -0.0321728207059)) < 1e-11);
  CHECK(max_abs_diff(v3(j["task7"]["H_N_500"]), Vec3(-0.26412649879, 0.252781849536, 0.0552687515227)) < 1e-11);
  CHECK(max_abs_diff(v3(j["task7"]["sigma_BN_100_torque"]), Vec3(-0.226861107827, -0.641386011151, 0.242549803685)) <
        1e-11);
}

TEST_CASE("tasks: Tasks 8-11 and the mode timeline against the published answers", "[app][published]") {
  const auto j = compute_tasks(Scenario{});
  CHECK(j["task8"]["K"].get<double>() == Approx(1.0 / 180.0).epsilon(1e-14));
  CHECK(j["task8"]["P"].get<double>() == Approx(1.0 / 6.0).epsilon(1e-14));
  CHECK(max_abs_diff(v3(j["task8"]["decay_time_s"]), Vec3(60, 90, 120)) < 1e-12);
  CHECK(max_abs_diff(v3(j["task8"]["damping"]), Vec3(1, 0.816496580928, 0.707106781187)) < 1e-11);
  // Six solutions agree on these to ~1e-9 (spec): 2e-9 admits that spread and nothing else
  // (a wrong mode, gain or frame moves them by 1e-3 or more).
  const std::map<std::string, std::map<std::string, Vec3>> published = {
      {"task8",
       {{"15", {0.265598639237, -0.159826437385, 0.473327875608}},
        {"100", {0.168829106503, 0.548230277173, 0.578865619193}},
        {"200", {-0.118127082117, -0.757860057730, -0.591489876848}},
        {"400", {-0.010111258240, -0.718841395727, -0.686068811283}}}},
      {"task9",
       {{"15", {0.291078347375, -0.191238347851, 0.453508186215}},
        {"100", {0.566121104390, -0.137392243438, 0.152206703716}},
        {"200", {0.795774662032, -0.459802810950, -0.126514986025}},
        {"400", {-0.652838393630, 0.534896430564, 0.174611230664}}}},
      {"task10",
       {{"15", {0.265436475169, -0.168787822482, 0.459491282616}},
        {"100", {0.156141996487, 0.221641126384, 0.343162371526}},
        {"200", {0.087275683137, 0.119349928007, 0.316186811260}},
        {"400", {0.004971963556, -0.016482511474, 0.342385298259}}}},
      {"task11",
       {{"300", {-0.044220567430, -0.738550626520, -0.630653109872}},
        {"2100", {-0.745765087341, 0.113922867889, 0.158123707515}},
        {"3400", {0.013172697132, 0.039800232923, 0.390695213463}},
        {"4400", {-0.433149232924, -0.732345355196, -0.187728823816}},
        {"5600", {-0.001150060000, -0.825955691270, -0.504436421287}}}},
  };
  for (const auto& [task, values] : published)
    for (const auto& [t, sigma] : values) {
      INFO(task << " at " << t << " s");
      CHECK(max_abs_diff(v3(j[task]["sigma_BN"][t]), sigma) < 2e-9);
    }
  // the timeline: sun 0-1918, nadir 1918-3057, gmo 3057-4067, nadir 4067-5469, sun 5469-6500
  const auto& sw = j["task11"]["mode_switches"];
  REQUIRE(sw.size() == 5);
  const double times[] = {0, 1918, 3057, 4067, 5469};
  const char* modes[] = {"sun", "nadir", "gmo", "nadir", "sun"};
  for (int i = 0; i < 5; ++i) {
    CHECK(sw[i]["t"].get<double>() == times[i]);
    CHECK(sw[i]["mode"].get<std::string>() == modes[i]);
  }
}

namespace {
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("marsatt-test-" + std::to_string(::getpid()) + "-" + name)).string();
}
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("each CSV column is its definition", "[app][csv]") {
  // The definitions written out here: H_N = [BN]^T [I] omega, T = 1/2 omega^T [I] omega, the
  // pointing angle 4 atan |sigma_BR| in degrees, u = -K sigma_BR - P omega_BR with the published
  // gains, [BR] = [BN][RN]^T, omega_BR = omega_BN - [BN] omega_RN, |sigma_RN| = 1 on sun rows.
  const Scenario scenario;
  const SimulationConfig cfg = scenario.simulation();
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(scenario.integrator_config(), body);
  // Streamed through the CSV writer that `marsatt run --out` uses, beside an in-memory Recorder.
  const std::string path = temp_path("history.csv");
  Recorder r;
  {
    CsvHistoryWriter writer(path);
    Fanout both({&writer, &r});
    (void)simulate(cfg, *integ, &both);
    writer.commit();
  }
  std::istringstream csv(read_text(path));
  std::remove(path.c_str());
  std::string line;
  std::getline(csv, line);
  CHECK(line ==
        "t,mode,sigma_BN_1,sigma_BN_2,sigma_BN_3,omega_BN_B_1,omega_BN_B_2,omega_BN_B_3,"
        "sigma_BR_1,sigma_BR_2,sigma_BR_3,omega_BR_B_1,omega_BR_B_2,omega_BR_B_3,"
        "u_B_1,u_B_2,u_B_3,H_N_1,H_N_2,H_N_3,T,pointing_error_deg,"
        "sigma_RN_1,sigma_RN_2,sigma_RN_3,omega_RN_N_1,omega_RN_N_2,omega_RN_N_3");
  const Mat3 I = Vec3(10.0, 5.0, 7.5).asDiagonal();
  const double K = 1.0 / 180.0, P = 1.0 / 6.0;
  std::map<std::string, int> rows_per_mode;
  std::size_t k = 0;
  double worst_H = 0, worst_T = 0, worst_u = 0, worst_angle = 0, worst_BR = 0, worst_wBR = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    REQUIRE(f.size() == 28);
    auto num = [&](int i) { return std::stod(f[static_cast<std::size_t>(i)]); };
    auto vec = [&](int i) { return Vec3(num(i), num(i + 1), num(i + 2)); };
    const double t = num(0);
    const std::string mode = f[1];
    const Vec3 sigma_BN = vec(2), omega = vec(5), sigma_BR = vec(8), omega_BR = vec(11), u = vec(14), H_N = vec(17);
    const double T = num(20), angle = num(21);
    const Vec3 sigma_RN = vec(22), omega_RN = vec(25);
    REQUIRE(k < r.samples.size());
    CHECK(t == r.samples[k].t);
    CHECK(max_abs_diff(sigma_BN, r.samples[k].x.head<3>()) == 0.0);  // shortest round trip
    ++k;
    ++rows_per_mode[mode];
    const Mat3 BN = mrp_to_dcm(sigma_BN), RN = mrp_to_dcm(sigma_RN);
    worst_H = std::max(worst_H, max_abs_diff(H_N, BN.transpose() * (I * omega)));
    worst_T = std::max(worst_T, std::abs(T - 0.5 * omega.dot(I * omega)));
    worst_u = std::max(worst_u, max_abs_diff(u, -K * sigma_BR - P * omega_BR));
    worst_angle = std::max(worst_angle, std::abs(angle - 4.0 * std::atan(sigma_BR.norm()) * 180.0 / kPi));
    worst_BR = std::max(worst_BR, max_abs_diff(mrp_to_dcm(sigma_BR), BN * RN.transpose()));
    worst_wBR = std::max(worst_wBR, max_abs_diff(omega_BR, omega - BN * omega_RN));
    CHECK(sigma_BN.norm() <= 1.0);
    CHECK(sigma_BR.norm() <= 1.0 + 1e-15);
    if (mode == "sun") CHECK(sigma_RN.norm() == Approx(1.0).margin(1e-12));
  }
  CHECK(k == 6501);
  // rounding of the shortest round-trip text and of the DCM products: a few ulps
  CHECK(worst_H < 1e-15);
  CHECK(worst_T < 1e-17);
  CHECK(worst_u < 1e-16);
  CHECK(worst_angle < 1e-9);
  CHECK(worst_BR < 1e-14);
  CHECK(worst_wBR < 1e-16);
  // the timeline in rows: sun 0-1917 and 5469-6500, nadir 1918-3056 and 4067-5468, gmo 3057-4066
  CHECK(rows_per_mode["sun"] == 1918 + 1032);
  CHECK(rows_per_mode["nadir"] == (3057 - 1918) + (5469 - 4067));
  CHECK(rows_per_mode["gmo"] == 4067 - 3057);
}

namespace {

// Every library field a scenario key can reach, by name.
std::map<std::string, double> fields(const Scenario& s) {
  const SimulationConfig c = s.simulation();
  const IntegratorConfig i = s.integrator_config();
  std::map<std::string, double> f;
  const std::pair<const char*, const CircularOrbit*> orbits[] = {{"lmo", &c.geometry.lmo}, {"gmo", &c.geometry.gmo}};
  for (const auto& [name, o] : orbits) {
    const std::string n(name);
    f[n + ".radius"] = o->radius_km();
    f[n + ".rate"] = o->rate_rad_s();
    f[n + ".raan"] = o->raan_rad();
    f[n + ".inclination"] = o->inclination_rad();
    f[n + ".theta0"] = o->theta0_rad();
  }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) f["inertia" + std::to_string(r) + std::to_string(k)] = c.inertia_B(r, k);
  for (int k = 0; k < 6; ++k) f["x0." + std::to_string(k)] = c.x0[k];
  f["law"] = static_cast<double>(c.law);
  for (int k = 0; k < 3; ++k) f["torque." + std::to_string(k)] = c.constant_torque_B[k];
  f["K"] = c.gains ? c.gains->K : -1;
  f["P"] = c.gains ? c.gains->P : -1;
  f["max_decay_time"] = c.requirements.max_decay_time_s;
  f["max_damping"] = c.requirements.max_damping;
  f["mode"] = c.fixed_mode ? static_cast<double>(*c.fixed_mode) : -1;
  f["cone"] = c.rules.gmo_cone_deg;
  f["timing"] = static_cast<double>(c.timing);
  f["period"] = c.control_period_s;
  f["gmo_rate"] = static_cast<double>(c.geometry.gmo_rate);
  f["gmo_rate_h"] = c.geometry.gmo_rate_h_s;
  f["gmo_dr_reversed"] = c.geometry.gmo_dr_reversed ? 1.0 : 0.0;
  f["gmo_rate_reading"] = static_cast<double>(c.geometry.gmo_rate_reading);
  f["gmo_rate_mapped_with_BR"] = c.geometry.gmo_rate_mapped_with_BR ? 1.0 : 0.0;
  f["sigma_BR_by_subtraction"] = c.sigma_BR_by_subtraction ? 1.0 : 0.0;
  f["segment_handoff"] = c.segment_handoff_s;
  f["reference_offset"] = c.reference_offset_s;
  f["mode_per_stage"] = c.mode_per_stage ? 1.0 : 0.0;
  f["final_time"] = c.final_time_s;
  f["output_interval"] = c.output_interval_s;
  f["kind"] = static_cast<double>(i.kind);
  f["rk4.dt"] = i.rk4.dt_s;
  f["rk4.switch"] = i.rk4.switch_mrp;
  f["rk4.switch_in_stages"] = i.rk4.switch_in_stages;
  f["erk.dt"] = i.erk.dt_s;
  f["erk.switch"] = i.erk.switch_mrp;
  f["erk.method"] = static_cast<double>(i.erk.method);
  f["cvode.method"] = static_cast<double>(i.cvode.method);
  f["cvode.rtol"] = i.cvode.rtol;
  f["cvode.atol_sigma"] = i.cvode.atol_sigma.value_or(-1);
  f["cvode.atol_omega"] = i.cvode.atol_omega.value_or(-1);
  f["cvode.max_steps"] = static_cast<double>(i.cvode.max_steps);
  f["cvode.max_total_steps"] = static_cast<double>(i.cvode.max_total_steps);
  f["cvode.max_order"] = i.cvode.max_order;
  f["cvode.max_step"] = i.cvode.max_step_s;
  f["cvode.jacobian"] = i.cvode.analytic_jacobian;
  f["cvode.switch"] = i.cvode.switch_mrp;
  f["arkode.method"] = static_cast<double>(i.arkode.method);
  f["arkode.rtol"] = i.arkode.rtol;
  f["arkode.atol_sigma"] = i.arkode.atol_sigma.value_or(-1);
  f["arkode.atol_omega"] = i.arkode.atol_omega.value_or(-1);
  f["arkode.max_steps"] = static_cast<double>(i.arkode.max_steps);
  f["arkode.max_total_steps"] = static_cast<double>(i.arkode.max_total_steps);
  f["arkode.max_step"] = i.arkode.max_step_s;
  f["arkode.switch"] = i.arkode.switch_mrp;
  f["splitting.method"] = static_cast<double>(i.splitting.method);
  f["splitting.dt"] = i.splitting.dt_s;
  f["splitting.axis_order"] = static_cast<double>(std::hash<std::string>{}(i.splitting.axis_order) % 1000003);
  return f;
}

}  // namespace

TEST_CASE("every scenario key changes exactly its own fields", "[app][scenario]") {
  // Each key set alone to a value different from its default; the fields it must change and
  // the value they must get (angles in the file are degrees, rates deg/s). Keys that share a
  // setting across integrators (dt_s, rtol, ...) change each integrator's copy.
  const double d2r = kPi / 180.0;
  struct Case {
    const char* toml;
    std::map<std::string, double> expect;
  };
  const std::vector<Case> cases = {
      {"[planet]\nradius_km = 3000.0", {}},  // only checks the orbits against it
      {"[planet]\nmu_km3_s2 = 40000.0", {}},  // used only with orbit_rates = "from_mu"
      {"[planet]\norbit_rates = \"from_mu\"",
       {{"lmo.rate", std::sqrt(42828.3 / std::pow(3796.19, 3))}, {"gmo.rate", std::sqrt(42828.3 / std::pow(20424.2, 3))}}},
      {"[lmo]\nradius_km = 3800.0", {{"lmo.radius", 3800.0}}},
      {"[lmo]\nrate_rad_s = 0.0009", {{"lmo.rate", 0.0009}}},
      {"[lmo]\nraan_deg = 21.0", {{"lmo.raan", 21.0 * d2r}}},
      {"[lmo]\ninclination_deg = 31.0", {{"lmo.inclination", 31.0 * d2r}}},
      {"[lmo]\ntheta0_deg = 61.0", {{"lmo.theta0", 61.0 * d2r}}},
      {"[gmo]\nradius_km = 20000.0", {{"gmo.radius", 20000.0}}},
      {"[gmo]\nrate_rad_s = 0.00007", {{"gmo.rate", 0.00007}}},
      {"[gmo]\nraan_deg = 1.0", {{"gmo.raan", 1.0 * d2r}}},
      {"[gmo]\ninclination_deg = 2.0", {{"gmo.inclination", 2.0 * d2r}}},
      {"[gmo]\ntheta0_deg = 251.0", {{"gmo.theta0", 251.0 * d2r}}},
      {"[spacecraft]\ninertia_kg_m2 = [[11.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 7.5]]", {{"inertia00", 11.0}}},
      {"[spacecraft]\nsigma_BN0 = [0.1, -0.4, 0.5]", {{"x0.0", 0.1}}},
      {"[spacecraft]\nomega_BN_B0_deg_s = [1.0, 2.0, -2.2]", {{"x0.4", 2.0 * d2r}}},
      {"[control]\nlaw = \"none\"", {{"law", static_cast<double>(ControlLaw::none)}}},
      {"[control]\ntiming = \"continuous\"", {{"timing", static_cast<double>(ControlTiming::continuous)}}},
      {"[control]\nmode = \"nadir\"", {{"mode", static_cast<double>(Mode::nadir)}}},
      // with dt_s = 0.5 (its own case below), which a 0.5 s period needs: a step must divide it
      {"[control]\nperiod_s = 0.5\n[integrator]\ndt_s = 0.5",
       {{"period", 0.5}, {"rk4.dt", 0.5}, {"erk.dt", 0.5}, {"splitting.dt", 0.5}}},
      {"[control]\ntorque_Nm = [0.0, 0.5, 0.0]", {{"torque.1", 0.5}}},
      {"[control]\nmax_decay_time_s = 100.0", {{"max_decay_time", 100.0}}},
      {"[control]\nmax_damping = 0.9", {{"max_damping", 0.9}}},
      {"[control]\nK = 0.01\nP = 0.2", {{"K", 0.01}, {"P", 0.2}}},
      {"[control]\ngmo_cone_deg = 30.0", {{"cone", 30.0}}},
      {"[control]\ngmo_rate = \"central\"", {{"gmo_rate", static_cast<double>(RateMethod::central)}}},
      {"[control]\ngmo_rate_h_s = 0.01", {{"gmo_rate_h", 0.01}}},
      {"[control]\ngmo_rate = \"backward\"", {{"gmo_rate", static_cast<double>(RateMethod::backward)}}},
      {"[control]\ngmo_dr = \"lmo_minus_gmo\"", {{"gmo_dr_reversed", 1.0}}},
      {"[planet]\norbit_rates = \"from_mu_lmo\"", {{"lmo.rate", std::sqrt(42828.3 / std::pow(3796.19, 3))}}},
      {"[planet]\norbit_rates = \"from_mu_gmo\"", {{"gmo.rate", std::sqrt(42828.3 / std::pow(20424.2, 3))}}},
      {"[control]\ngmo_rate_reading = \"upper\"", {{"gmo_rate_reading", static_cast<double>(TildeReading::upper)}}},
      {"[control]\ngmo_rate_map = \"BRc\"", {{"gmo_rate_mapped_with_BR", 1.0}}},
      {"[control]\nsigma_BR = \"subtraction\"", {{"sigma_BR_by_subtraction", 1.0}}},
      {"[control]\nsegment_handoff_s = 0.5", {{"segment_handoff", 0.5}}},
      // whole control periods: -2 steps of the course's 1 s
      {"[control]\nreference_offset_steps = -2", {{"reference_offset", -2.0}}},
      {"[control]\ntiming = \"stagewise\"\nstage_mode = \"stage\"",
       {{"timing", static_cast<double>(ControlTiming::continuous)}, {"mode_per_stage", 1.0}}},
      // K = P^2 / 5 with P = 2 * 10 / 120 (max decay 120 s on I = 10, critical damping on I = 5)
      {"[control]\ngain_decimals = 5", {{"K", 0.00556}, {"P", 0.16667}}},
      {"[integrator]\nswitch_mrp_in_stages = true", {{"rk4.switch_in_stages", 1.0}}},
      {"[control]\ntiming = \"stagewise\"", {{"timing", static_cast<double>(ControlTiming::continuous)}}},
      {"[simulation]\nfinal_time_s = 100.0", {{"final_time", 100.0}}},
      {"[simulation]\noutput_interval_s = 2.0", {{"output_interval", 2.0}}},
      {"[integrator]\nkind = \"cvode\"", {{"kind", static_cast<double>(IntegratorKind::cvode)}}},
      {"[integrator]\ndt_s = 0.5", {{"rk4.dt", 0.5}, {"erk.dt", 0.5}, {"splitting.dt", 0.5}}},
      {"[integrator]\naxis_order = \"min-mid-max\"",
       {{"splitting.axis_order", static_cast<double>(std::hash<std::string>{}("min-mid-max") % 1000003)}}},
      {"[integrator]\nkind = \"splitting\"\nmethod = \"lp4\"",
       {{"kind", static_cast<double>(IntegratorKind::splitting)},
        {"splitting.method", static_cast<double>(SplittingMethod::lp4)}}},
      {"[integrator]\nswitch_mrp = false",
       {{"rk4.switch", 0}, {"erk.switch", 0}, {"cvode.switch", 0}, {"arkode.switch", 0}}},
      {"[integrator]\nkind = \"erk\"\nmethod = \"fehlberg8\"",
       {{"kind", static_cast<double>(IntegratorKind::erk)}, {"erk.method", static_cast<double>(ErkMethod::fehlberg8)}}},
      {"[integrator]\nkind = \"arkode\"\nmethod = \"verner6\"",
       {{"kind", static_cast<double>(IntegratorKind::arkode)},
        {"arkode.method", static_cast<double>(ErkMethod::verner6)}}},
      {"[integrator]\nkind = \"cvode\"\nmethod = \"bdf\"",
       {{"kind", static_cast<double>(IntegratorKind::cvode)}, {"cvode.method", static_cast<double>(CvodeMethod::bdf)}}},
      {"[integrator]\nrtol = 1e-9", {{"cvode.rtol", 1e-9}, {"arkode.rtol", 1e-9}}},
      {"[integrator]\natol_sigma = 1e-9", {{"cvode.atol_sigma", 1e-9}, {"arkode.atol_sigma", 1e-9}}},
      {"[integrator]\natol_omega_rad_s = 1e-9", {{"cvode.atol_omega", 1e-9}, {"arkode.atol_omega", 1e-9}}},
      {"[integrator]\nmax_steps = 500", {{"cvode.max_steps", 500}, {"arkode.max_steps", 500}}},
      {"[integrator]\nmax_total_steps = 5000", {{"cvode.max_total_steps", 5000}, {"arkode.max_total_steps", 5000}}},
      {"[integrator]\nmax_order = 5", {{"cvode.max_order", 5}}},
      {"[integrator]\nmax_step_s = 3.0", {{"cvode.max_step", 3.0}, {"arkode.max_step", 3.0}}},
      {"[integrator]\nanalytic_jacobian = false", {{"cvode.jacobian", 0}}},
  };
  const std::map<std::string, double> defaults = fields(Scenario{});
  std::set<std::string> keys_covered;
  for (const Case& c : cases) {
    INFO(c.toml);
    const Scenario s = parse_scenario(c.toml, "case.toml");
    const std::map<std::string, double> got = fields(s);
    for (const auto& [name, value] : got) {
      const auto e = c.expect.find(name);
      if (e != c.expect.end()) {
        INFO(name);
        CHECK(value == Approx(e->second).epsilon(1e-15));
        CHECK(value != defaults.at(name));  // the case really is a change
      } else {
        INFO(name << " changed by a key that should not touch it");
        CHECK(value == defaults.at(name));
      }
    }
    for (const auto& [key, line] : s.key_lines) keys_covered.insert(key);
  }
  // every key of the file format is exercised (the dump lists them all)
  std::istringstream dump(dump_scenario(Scenario{}));
  std::string section;
  for (std::string line; std::getline(dump, line);) {
    if (line.rfind("[", 0) == 0) section = line.substr(1, line.find(']') - 1);
    std::string l = line.rfind("# ", 0) == 0 && line.find(" =") != std::string::npos ? line.substr(2) : line;
    const auto eq = l.find(" =");
    if (eq == std::string::npos || l.rfind("#", 0) == 0) continue;
    const std::string key = l.substr(0, eq);
    if (key.find(' ') != std::string::npos) continue;  // a comment, not a key
    INFO("key " << section << "." << key << " has no mapping case");
    CHECK(keys_covered.count(section + "." + key) == 1);
  }
}

TEST_CASE("the tasks table prints zeros without a sign", "[app][tasks]") {
  // Task 1's r_GMO_N z component is -0.0 (an equatorial orbit): the JSON keeps IEEE's -0.0, the
  // table, for people, prints 0.
  const auto j = compute_tasks(Scenario{});
  REQUIRE(std::signbit(j["task1"]["r_GMO_N_1150"][2].get<double>()));
  const std::string table = tasks_table(j);
  CHECK(table.find("-19697.6427606, 0)") != std::string::npos);
  std::size_t at = 0;
  while ((at = table.find("-0", at)) != std::string::npos) {
    const char next = at + 2 < table.size() ? table[at + 2] : '\n';
    // -0.5 and 1e-05 are numbers; "-0" followed by , ) or a space is a signed zero
    CHECK(std::string(",) \n").find(next) == std::string::npos);
    ++at;
  }
}

TEST_CASE("step_run: a window's last step is the step from their sample before it", "[app][defects]") {
  // Their 12 s are the course's run, sampled every second, with sigma at 10 s moved by 1e-6. The
  // step from their state at 9 s (the course's) reaches the course's state at 10 s, whether every
  // step is run or the step is the last of a window that the next window starts from (issue 40's
  // windows: the next window's start once overwrote it with their state, a defect of 0).
  Scenario s;
  s.final_time_s = 12.0;
  const SimulationConfig cfg = s.simulation();
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(s.integrator_config(), body);
  Recorder course;
  simulate(cfg, *integ, &course);
  REQUIRE(course.samples.size() == 13);
  studies::Trajectory theirs;
  for (const Sample& x : course.samples) {
    theirs.t.push_back(x.t);
    theirs.sigma_BN.push_back(x.x.head<3>());
    theirs.omega_BN_B.push_back(x.x.tail<3>());
  }
  theirs.sigma_BN[10][0] += 1e-6;
  const Vec3 course_10 = course.samples[10].x.head<3>();
  const studies::StepRun every = studies::step_run(s, theirs);
  const studies::StepRun windows = studies::step_run(s, theirs, {{0, 10}, {10, 12}});
  // (the same RK4 step from the same state as the course's run: equal to roundoff)
  CHECK((every.reached[10].head<3>() - course_10).norm() < 1e-14);
  CHECK((windows.reached[10].head<3>() - course_10).norm() < 1e-14);
  CHECK((windows.reached[11].head<3>() - every.reached[11].head<3>()).norm() < 1e-14);
  // the first window's start is their first state, as the scenario holds it
  CHECK((windows.reached[0] - every.from[0]).norm() == 0.0);
}
