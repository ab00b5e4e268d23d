// The high-order one-step integrators: erk (native, fixed step) and arkode (SUNDIALS ARKStep)
// on SUNDIALS' Butcher tables. Orders measured against the exact Euler-Poinsot solution, Tasks
// 7-11 against the converged sampled-control solution, events, statistics, failures.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>  // before SUNDIALS' header, which uses FILE without it

#include <arkode/arkode_butcher_erk.h>

#include "helpers.hpp"
#include "marsatt/errors.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/simulation.hpp"

using namespace marsatt;
using marsatt::test::capstone_body;
using marsatt::test::attitude_diff;
using marsatt::test::max_abs_diff;

namespace {
const ErkMethod kMethods[] = {ErkMethod::dopri5, ErkMethod::verner6, ErkMethod::fehlberg8};


std::unique_ptr<Integrator> fixed(bool native, ErkMethod m, double h) {
  if (native) {
    ErkSettings s;
    s.method = m;
    s.dt_s = h;
    return std::make_unique<ErkIntegrator>(capstone_body, s);
  }
  ArkodeSettings s;
  s.method = m;
  s.fixed_step_s = h;
  return std::make_unique<ArkodeIntegrator>(capstone_body, s);
}

}  // namespace

TEST_CASE("the generated tables are ARKodeButcherTable_LoadERK's to the bit", "[erk]") {
  // erk's tables are generated at build time (lib/tools/erk_tables.cpp) so that a build without
  // SUNDIALS has them: every coefficient must read back as the double ARKODE holds, bit for bit.
  const ARKODE_ERKTableID ids[] = {ARKODE_DORMAND_PRINCE_7_4_5, ARKODE_VERNER_8_5_6, ARKODE_FEHLBERG_13_7_8};
  auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  for (int m = 0; m < 3; ++m) {
    INFO(erk_method_name(kMethods[m]));
    ARKodeButcherTable B = ARKodeButcherTable_LoadERK(ids[m]);
    REQUIRE(B != nullptr);
    const ButcherTable t = load_butcher_table(kMethods[m]);
    CHECK(t.stages == B->stages);
    CHECK(t.order == B->q);
    CHECK(t.embedded_order == B->p);
    int differing = 0;
    for (int i = 0; i < B->stages; ++i) {
      differing += bits(t.b[i]) != bits(B->b[i]);
      differing += bits(t.c[i]) != bits(B->c[i]);
      for (int j = 0; j < B->stages; ++j) differing += bits(t.A[i][j]) != bits(B->A[i][j]);
    }
    CHECK(differing == 0);
    ARKodeButcherTable_Free(B);
  }
}

TEST_CASE("the tables come from SUNDIALS with their nominal orders and consistent nodes", "[erk]") {
  const int stages[] = {7, 8, 13}, orders[] = {5, 6, 8};
  for (int i = 0; i < 3; ++i) {
    const ButcherTable t = load_butcher_table(kMethods[i]);
    INFO(erk_method_name(kMethods[i]));
    CHECK(t.stages == stages[i]);
    CHECK(t.order == orders[i]);
    double sum_b = 0;
    for (int r = 0; r < t.stages; ++r) {
      double row = 0;
      for (int c = 0; c < r; ++c) row += t.A[r][c];
      CHECK(row == Approx(t.c[r]).margin(1e-14));  // c_i = sum_j a_ij
      for (int c = r; c < t.stages; ++c) CHECK(t.A[r][c] == 0.0);  // explicit
      sum_b += t.b[r];
    }
    CHECK(sum_b == Approx(1.0).margin(1e-14));
  }
  // Dormand-Prince's 7th stage only serves the error estimate (b_7 = 0, first-same-as-last):
  // a fixed step skips it.
  CHECK(load_butcher_table(ErkMethod::dopri5).needed_stages == 6);
  // Verner's 8th stage likewise (b_8 = 0, used by no other stage).
  CHECK(load_butcher_table(ErkMethod::verner6).needed_stages == 7);
}

TEST_CASE("measured convergence order of each table, erk and fixed-step arkode", "[erk][arkode][order]") {
  // Torque-free to one omega period (512 s) against the exact solution. The steps keep the
  // errors between ~1e-4 (asymptotic) and ~1e-13 (above roundoff: 512/h steps of ~1e-16).
  // This is the test that catches SUNDIALS 6.4.1's ERKStep bug (Verner 6 at about order 3).
  const EulerPoinsot exact(capstone_inertia(), capstone_initial_state());
  const Vec3 truth = exact.state(512.0).head<3>();
  const std::vector<double> hs[] = {{8, 4, 2, 1}, {8, 4, 2, 1}, {16, 8, 4}};
  const double nominal[] = {5, 6, 8};
  for (bool native : {true, false})
    for (int i = 0; i < 3; ++i) {
      std::vector<double> errs;
      for (double h : hs[i]) {
        auto integ = fixed(native, kMethods[i], h);
        integ->reset(0.0, capstone_initial_state());
        integ->advance(512.0);
        errs.push_back(attitude_diff(integ->state().head<3>(), truth));
        CHECK(integ->stats().steps == static_cast<long long>(512.0 / h));  // fixed means fixed
      }
      const double p = test::fitted_order(hs[i], errs);
      INFO((native ? "erk " : "arkode ") << erk_method_name(kMethods[i]) << ": measured order " << p);
      CHECK(std::abs(p - nominal[i]) < 0.3);
    }
}

TEST_CASE("erk and fixed-step arkode take the same steps on the same table", "[erk][arkode]") {
  // Two implementations of one method: they agree to roundoff, not to truncation error.
  for (ErkMethod m : kMethods) {
    auto a = fixed(true, m, 2.0), b = fixed(false, m, 2.0);
    for (auto* i : {a.get(), b.get()}) {
      i->reset(0.0, capstone_initial_state());
      i->advance(1000.0);
    }
    INFO(erk_method_name(m));
    CHECK(attitude_diff(a->state().head<3>(), b->state().head<3>()) < 1e-12);
    CHECK(a->stats().mrp_switches == b->stats().mrp_switches);
  }
}

TEST_CASE("erk and tight arkode against the converged sampled-control solution, Tasks 7-11", "[erk][arkode][mission]") {
  // Truth: RK4 at dt = 1/64 s with the same 1 s hold (truncation ~6e-9 / 64^4 ~ 1e-16; it
  // agrees with fehlberg8 to ~1e-14). Tolerances: about 5x the errors measured at h = 1 s.
  // Task 7 turns fast (up to ~0.3 rad per step with the constant torque), so its truncation
  // errors are larger: RK4 at 1 s misses it by 4e-7, dopri5 by 1e-8, verner6 by 4.5e-9.
  // Tasks 8-11 measured: dopri5 2.7e-12, verner6 3.1e-13, fehlberg8 1.3e-14 (RK4: ~6e-9).
  // arkode at rtol 1e-12: fehlberg8 <= 9e-14, dopri5 <= 2.5e-13 (its error control at work).
  Rk4Integrator fine(capstone_body, {1.0 / 64.0});
  struct Run {
    std::unique_ptr<Integrator> integ;
    double tol_free, tol_torque, tol_controlled;
  };
  std::vector<Run> runs;
  runs.push_back({fixed(true, ErkMethod::dopri5, 1.0), 2.5e-10, 5e-8, 1.5e-11});
  runs.push_back({fixed(true, ErkMethod::verner6, 1.0), 2e-11, 2e-8, 2e-12});
  runs.push_back({fixed(true, ErkMethod::fehlberg8, 1.0), 5e-13, 5e-13, 1e-13});
  ArkodeSettings tight;  // the check: arkode fehlberg8 at rtol 1e-12 (measured <= 9e-14)
  tight.rtol = 1e-12;
  tight.method = ErkMethod::fehlberg8;
  runs.push_back({std::make_unique<ArkodeIntegrator>(capstone_body, tight), 1e-12, 1e-12, 1e-12});
  tight.method = ErkMethod::dopri5;  // the default (measured <= 2.5e-13)
  runs.push_back({std::make_unique<ArkodeIntegrator>(capstone_body, tight), 1.5e-12, 1.5e-12, 1.5e-12});
  for (const test::TaskCase& k : test::task_cases()) {
    const Recording truth = simulate_recorded(k.cfg, fine);
    for (Run& run : runs) {
      const Recording r = simulate_recorded(k.cfg, *run.integ);
      double err = 0;
      for (double t : k.times) err = std::max(err, attitude_diff(truth.at(t).x.head<3>(), r.at(t).x.head<3>()));
      INFO(k.name << " " << run.integ->name() << " " << run.integ->settings().front().second << ": max error " << err);
      const double tol = k.cfg.law == ControlLaw::none       ? run.tol_free
                         : k.cfg.law == ControlLaw::constant ? run.tol_torque
                                                             : run.tol_controlled;
      CHECK(err < tol);
    }
  }
}

TEST_CASE("MRP switches: erk and arkode switch as often as RK4, and sigma stays short", "[erk][arkode][events]") {
  Rk4Integrator rk(capstone_body, {1.0});
  rk.reset(0.0, capstone_initial_state());
  rk.advance(6500.0);
  REQUIRE(rk.stats().mrp_switches > 10);
  ArkodeSettings adaptive;
  adaptive.rtol = 1e-10;
  std::vector<std::unique_ptr<Integrator>> integs;
  integs.push_back(fixed(true, ErkMethod::verner6, 1.0));
  integs.push_back(std::make_unique<ArkodeIntegrator>(capstone_body, adaptive));
  for (auto& i : integs) {
    i->reset(0.0, capstone_initial_state());
    double max_norm = 0;
    for (int k = 1; k <= 6500; ++k) {
      i->advance(k);
      max_norm = std::max(max_norm, i->state().head<3>().norm());
    }
    INFO(i->name());
    CHECK(i->stats().mrp_switches == rk.stats().mrp_switches);
    CHECK(max_norm <= 1.0);
    CHECK(i->stats().root_events == 0);  // switched after a step, not at a located root
    CHECK(i->stats().restarts == 0);     // and a switch is not a restart (the input never changed)
  }
}

TEST_CASE("arkode statistics survive resets; a changed input is a cheap Reset", "[arkode]") {
  ArkodeSettings s;
  s.rtol = 1e-10;
  ArkodeIntegrator alt(capstone_body, s), steady(capstone_body, s);
  alt.reset(0.0, capstone_initial_state());
  steady.reset(0.0, capstone_initial_state());
  long long last_steps = 0, last_rhs = 0;
  for (int k = 1; k <= 50; ++k) {
    alt.hold_input(Vec3(k % 2 ? 1e-4 : -1e-4, 0.0, 0.0));
    alt.advance(k);
    steady.advance(k);
    REQUIRE(alt.stats().steps > last_steps);
    REQUIRE(alt.stats().rhs_evals > last_rhs);
    last_steps = alt.stats().steps;
    last_rhs = alt.stats().rhs_evals;
  }
  CHECK(alt.stats().restarts == 49);  // the first input needs none; switches are not restarts
  CHECK(steady.stats().restarts == 0);
  // Reset keeps the step size: a restart costs at most one extra step, unlike a ReInit's
  // re-estimated first step (measured: the same step count for both here).
  CHECK(alt.stats().steps <= steady.stats().steps + 50);
  alt.reset(0.0, capstone_initial_state());
  CHECK(alt.stats().steps == 0);
  CHECK(alt.stats().rhs_evals == 0);
  CHECK(alt.stats().restarts == 0);
}

TEST_CASE("erk reports its steps, evaluations and largest rotation like RK4", "[erk]") {
  auto integ = fixed(true, ErkMethod::fehlberg8, 0.5);
  integ->reset(0.0, capstone_initial_state());
  integ->advance(100.0);
  CHECK(integ->stats().steps == 200);
  CHECK(integ->stats().rhs_evals == 200 * load_butcher_table(ErkMethod::fehlberg8).needed_stages);
  // |omega(0)| = 3.0 deg/s and torque-free |omega| stays within a few % of it
  const double w0 = capstone_initial_state().tail<3>().norm();
  CHECK(integ->stats().max_step_rotation_rad == Approx(w0 * 0.5).epsilon(0.1));
}

TEST_CASE("erk and arkode failure paths give clear errors", "[erk][arkode][errors]") {
  ErkSettings bad_dt;
  bad_dt.dt_s = 0.0;
  CHECK_THROWS_WITH(ErkIntegrator(capstone_body, bad_dt), Catch::Contains("erk step dt"));
  // a step that does not divide the control period is refused, not silently clipped
  ErkSettings odd;
  odd.dt_s = 0.3;
  ErkIntegrator erk(capstone_body, odd);
  SimulationConfig cfg;
  cfg.final_time_s = 10;
  CHECK_THROWS_WITH(simulate_recorded(cfg, erk), Catch::Contains("erk step h (0.3 s) must divide the control period (1 s)"));
  // RK4 the same: dt = 5 used to run as dt = 1 (every step clipped at the control instant), and
  // 0.7 as 0.7 + 0.3; a divisor runs with exactly span / dt steps
  for (const double dt : {5.0, 3.0, 0.7}) {
    Rk4Settings r;
    r.dt_s = dt;
    Rk4Integrator rk(capstone_body, r);
    try {
      simulate_recorded(cfg, rk);
      FAIL("rk4 dt " << dt << " accepted");
    } catch (const InvalidSetting& e) {
      CHECK(e.setting() == "rk4.dt_s");
      CHECK_THAT(e.what(), Catch::Contains("must divide the control period (1 s)"));
    }
  }

  ArkodeSettings bad;
  bad.rtol = 1e-16;
  CHECK_THROWS_WITH(ArkodeIntegrator(capstone_body, bad), Catch::Contains("arkode rtol"));
  bad = {};
  bad.max_steps = 0;
  CHECK_THROWS_WITH(ArkodeIntegrator(capstone_body, bad), Catch::Contains("max_steps"));

  // too much work: the flag's name and the time
  ArkodeSettings few;
  few.rtol = 1e-12;
  few.max_total_steps = 50;
  ArkodeIntegrator ark(capstone_body, few);
  ark.reset(0.0, capstone_initial_state());
  try {
    ark.advance(6500.0);
    FAIL("expected ARK_TOO_MUCH_WORK");
  } catch (const ArkodeError& e) {
    CHECK(e.flag_name() == "ARK_TOO_MUCH_WORK");
    CHECK(e.time() > 0.0);
    CHECK_THAT(e.what(), Catch::Contains("arkode") && Catch::Contains("t = "));
  }
  ArkodeSettings per_call;
  per_call.rtol = 1e-12;
  per_call.max_steps = 5;
  // with switching, each call is one step (one-step mode); the per-call limit bites without it
  per_call.switch_mrp = false;
  ArkodeIntegrator ark3(capstone_body, per_call);
  ark3.reset(0.0, capstone_initial_state());
  CHECK_THROWS_MATCHES(ark3.advance(6500.0), ArkodeError, Catch::Matchers::Predicate<ArkodeError>([](const ArkodeError& e) {
                         return e.flag_name() == "ARK_TOO_MUCH_WORK";
                       }));

  // an exception inside the RHS is latched and rethrown after ARKStepEvolve returns
  test::ThrowingLaw law;
  ArkodeIntegrator ark4(capstone_body, ArkodeSettings{});
  ark4.reset(0.0, capstone_initial_state());
  ark4.set_law(&law);
  CHECK_THROWS_MATCHES(ark4.advance(10.0), std::domain_error, Catch::Message("torque model failed"));
  ark4.set_law(nullptr);
  ark4.reset(0.0, capstone_initial_state());
  ark4.advance(10.0);
  CHECK(ark4.time() == 10.0);
}

TEST_CASE("continuous control runs on erk and arkode and agrees with CVODE", "[erk][arkode][events]") {
  SimulationConfig cfg;
  cfg.timing = ControlTiming::continuous;
  cfg.final_time_s = 2500;
  cfg.output_interval_s = 10;
  CvodeSettings cs;
  cs.rtol = 1e-11;
  CvodeIntegrator cv(capstone_body, cs);
  ArkodeSettings as;
  as.rtol = 1e-11;
  ArkodeIntegrator ark(capstone_body, as);
  const Recording a = simulate_recorded(cfg, cv), b = simulate_recorded(cfg, ark);
  REQUIRE(b.mode_switches.size() == a.mode_switches.size());
  for (std::size_t i = 0; i < a.mode_switches.size(); ++i)
    CHECK(b.mode_switches[i].t == Approx(a.mode_switches[i].t).margin(1e-6));
  // ARKODE locates the events on its degree-5 interpolant: ~1e-8 there, not 1e-11
  CHECK(attitude_diff(a.samples.back().x.head<3>(), b.samples.back().x.head<3>()) < 1e-6);
}

TEST_CASE("erk evaluates each stage at its own time: a time-dependent torque", "[erk]") {
  // A smooth torque u(t) inside the right-hand side, no events: erk at h = 1 s must agree with
  // CVODE at rtol 1e-13 to their truncation errors (measured 4e-11 for dopri5, 6e-12 for
  // fehlberg8: CVODE's share); every stage taken at the step's start time misses by 4e-2.
  struct Sine final : ContinuousLaw {
    Vec3 torque(double t, const State&) const override { return Vec3(1e-3 * std::sin(0.05 * t), -5e-4 * std::cos(0.03 * t), 0.0); }
    int num_events() const override { return 0; }
    void event_functions(double, const State&, double*) const override {}
    void update(double, const State&) override {}
  } law;
  CvodeSettings cs;
  cs.rtol = 1e-13;
  CvodeIntegrator cv(capstone_body, cs);
  cv.reset(0.0, capstone_initial_state());
  cv.set_law(&law);
  cv.advance(500.0);
  for (ErkMethod m : kMethods) {
    auto erk = fixed(true, m, 1.0);
    erk->reset(0.0, capstone_initial_state());
    erk->set_law(&law);
    erk->advance(500.0);
    INFO(erk_method_name(m));
    CHECK(attitude_diff(erk->state().head<3>(), cv.state().head<3>()) < 1e-10);
  }
}

TEST_CASE("fixed steps are taken by index: exactly span / dt steps, no slivers", "[erk][rk4][splitting]") {
  // The mission at dt = 0.1 took 68 072 steps instead of 65 000 (an accumulated time and a
  // last-step test relative to dt added ~9e-13 s slivers); 0.2: +13.7 %.
  SimulationConfig cfg;  // the 6500 s mission, 1 s control period
  for (const double dt : {0.1, 0.2, 0.25, 0.05, 1.0 / 3.0, 1.0}) {
    const long long steps = std::llround(6500.0 / dt);
    IntegratorConfig ic;
    ic.rk4.dt_s = ic.erk.dt_s = ic.splitting.dt_s = dt;
    for (IntegratorKind kind : {IntegratorKind::rk4, IntegratorKind::erk, IntegratorKind::splitting}) {
      ic.kind = kind;
      auto integ = make_integrator(ic, capstone_body);
      INFO(integ->name() << " dt " << dt);
      const SimulationResult r = simulate(cfg, *integ);
      CHECK(r.stats.steps == steps);
      // RHS evaluations per step: RK4 4; erk verner6 7 (Verner 8-5-6 has 8 stages, the 8th only
      // for the embedded 5th-order estimate: its weight b_8 is 0); splitting none
      const long long per_step = kind == IntegratorKind::rk4 ? 4 : (kind == IntegratorKind::erk ? 7 : 0);
      CHECK(r.stats.rhs_evals == per_step * steps);
      CHECK(r.last.t == 6500.0);
    }
  }
  // a span that is not a whole number of steps: the full steps, then one clipped to the end
  Rk4Integrator rk(capstone_body, Rk4Settings{});
  rk.reset(0.0, capstone_initial_state());
  rk.advance(2.5);
  CHECK(rk.stats().steps == 3);
  CHECK(rk.time() == 2.5);
}
