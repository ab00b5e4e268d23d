// Lie-Poisson splitting: orders against the exact Euler-Poinsot solution, |H| and N_H kept to
// roundoff, the energy error bounded, the exact-drift method exact, the torque as kicks on
// Tasks 7-11, a general inertia in its principal frame, and the refusals.
#include <catch2/catch.hpp>

#include <cmath>

#include "helpers.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/simulation.hpp"

using namespace marsatt;
using marsatt::test::capstone_body;
using marsatt::test::attitude_diff;
using marsatt::test::max_abs_diff;

namespace {
constexpr double kEps = 2.220446049250313e-16;

SplittingSettings settings(SplittingMethod m, double h, const std::string& order = SplittingSettings{}.axis_order) {
  SplittingSettings s;
  s.method = m;
  s.dt_s = h;
  s.axis_order = order;
  return s;
}
// max over samples every 10 s of |T/T0 - 1| and of |N_H - N_H0| / |H0|, up to tf
std::pair<double, double> invariant_errors(Integrator& integ, double tf, double every = 10.0) {
  const State x0 = capstone_initial_state();
  integ.reset(0.0, x0);
  const double T0 = capstone_body.kinetic_energy(x0);
  const Vec3 H0 = capstone_body.momentum_N(x0);
  double eT = 0, eH = 0;
  for (double t = every; t <= tf + 1e-9; t += every) {
    integ.advance(t);
    eT = std::max(eT, std::abs(capstone_body.kinetic_energy(integ.state()) / T0 - 1.0));
    eH = std::max(eH, (capstone_body.momentum_N(integ.state()) - H0).norm() / H0.norm());
  }
  return {eT, eH};
}
const char* kOrders[] = {"min-mid-max", "min-max-mid", "mid-min-max", "mid-max-min", "max-min-mid", "max-mid-min"};
}  // namespace

TEST_CASE("splitting: measured order 2 (lp2, every axis order) and 4 (lp4)", "[splitting][order]") {
  const EulerPoinsot exact(capstone_inertia(), capstone_initial_state());
  const Vec3 truth = exact.state(512.0).head<3>();
  auto order_of = [&](SplittingMethod m, const std::vector<double>& hs, const std::string& axes) {
    std::vector<double> errs;
    for (double h : hs) {
      SplittingIntegrator s(capstone_body, settings(m, h, axes));
      s.reset(0.0, capstone_initial_state());
      s.advance(512.0);
      errs.push_back(attitude_diff(s.state().head<3>(), truth));
    }
    return test::fitted_order(hs, errs);
  };
  for (const char* axes : kOrders) {
    INFO("lp2 " << axes);
    CHECK(std::abs(order_of(SplittingMethod::lp2, {4, 2, 1, 0.5}, axes) - 2.0) < 0.1);  // measured 2.00-2.05
  }
  const double p4 = order_of(SplittingMethod::lp4, {8, 4, 2, 1}, SplittingSettings{}.axis_order);
  INFO("lp4 measured order " << p4);
  CHECK(std::abs(p4 - 4.0) < 0.1);  // measured 3.98
}

TEST_CASE("splitting: |H| and N_H kept to a few roundoffs per step over 1e5 s", "[splitting][invariants]") {
  for (SplittingMethod m : {SplittingMethod::lp2, SplittingMethod::lp4}) {
    SplittingIntegrator s(capstone_body, settings(m, 1.0));
    const auto [eT, eH] = invariant_errors(s, 1e5, 1000.0);
    INFO(splitting_method_name(m) << ": N_H error " << eH << ", energy error " << eT);
    // 1e5 steps of exact rotations: the rounding of each walks the vector, so the drift stays
    // below 1 unit roundoff per step (measured ~1e-13, against RK4 dt = 1 s: 5e-6)
    CHECK(eH < 1e5 * kEps);
    CHECK(std::abs(capstone_body.momentum_B(s.state()).norm() / capstone_body.momentum_N(capstone_initial_state()).norm() - 1.0) <
          1e5 * kEps);
  }
}

TEST_CASE("splitting: the energy error is bounded, no secular growth from 6500 s to 1e5 s", "[splitting][invariants]") {
  for (SplittingMethod m : {SplittingMethod::lp2, SplittingMethod::lp4}) {
    SplittingIntegrator a(capstone_body, settings(m, 1.0)), b(capstone_body, settings(m, 1.0));
    const double e_short = invariant_errors(a, 6500.0).first, e_long = invariant_errors(b, 1e5).first;
    INFO(splitting_method_name(m) << ": max energy error " << e_short << " to 6500 s, " << e_long << " to 1e5 s");
    // bounded: the maximum over 15x the horizon is the same oscillation (measured ratio ~1.0);
    // RK4's grows in proportion (15x, below)
    CHECK(e_long < 1.5 * e_short);
  }
  Rk4Integrator rk_a(capstone_body, {1.0}), rk_b(capstone_body, {1.0});
  const double r_short = invariant_errors(rk_a, 6500.0).first, r_long = invariant_errors(rk_b, 1e5).first;
  CHECK(r_long > 10 * r_short);
}

TEST_CASE("splitting exact: the exact solution to roundoff over 6500 s", "[splitting][exact]") {
  const EulerPoinsot exact(capstone_inertia(), capstone_initial_state());
  SplittingIntegrator s(capstone_body, settings(SplittingMethod::exact, 10.0));
  s.reset(0.0, capstone_initial_state());
  double worst = 0;
  for (double t = 100.0; t <= 6500.0; t += 100.0) {
    s.advance(t);
    worst = std::max(worst, attitude_diff(s.state().head<3>(), exact.state(t).head<3>()));
  }
  // 650 steps of the exact flow restarted from a rounded state: ~1e-15 each (measured 5e-13
  // at most, the exact solution's own evaluation included); lp2 at 10 s misses by 0.1 rad
  CHECK(worst < 2e-12);
}

TEST_CASE("splitting exact: near a pure spin, advanced a second at a time, within 1e-13 rad of the truth", "[splitting][exact]") {
  // omega0 = (2, eps, eps) deg/s, 6500 one-second advances as the driver makes them, against the
  // independent long-double truth (helpers.hpp, good to 2e-15). The old method lost 5.5e-9 at
  // eps = 1e-3 deg/s, 7.8e-3 rad at 1e-6 and threw "pure spin" at 1e-7; erk fehlberg8 at
  // h = 1/8 s is itself off by up to 2e-12 here (its rounding), so it cannot judge 1e-13.
  for (double eps_deg : {1e-3, 1e-6, 1e-7, 1e-12, 0.0}) {
    INFO("eps " << eps_deg << " deg/s");
    const State x0 = make_state(capstone_initial_state().head<3>(), Vec3(deg_to_rad(2.0), deg_to_rad(eps_deg), deg_to_rad(eps_deg)));
    SplittingIntegrator s(capstone_body, settings(SplittingMethod::exact, 1.0));
    s.reset(0.0, x0);
    s.hold_input(Vec3::Zero());
    for (int k = 1; k <= 6500; ++k) s.advance(k);
    const auto truth = test::torque_free_truth(Vec3(10, 5, 7.5), x0, 6500.0);
    CHECK(test::angle_to(s.state().head<3>(), truth) < 1e-13);
    CHECK(test::omega_error(s.state().tail<3>(), truth) < 1e-16);
  }
}

TEST_CASE("splitting exact: nadir pointing, a spin about the middle axis with kicks, completes at order 4", "[splitting][exact]") {
  // Task 9's nadir pointing over 6500 s: the capstone_body settles into a spin about its middle axis at
  // the orbit rate, next to the separatrix (k' ~ 1e-6), where the old method threw "on the
  // separatrix" at t = 1516 s. The truth: erk fehlberg8 at h = 1/8 s with the same 1 s hold.
  SimulationConfig cfg;
  cfg.fixed_mode = Mode::nadir;
  cfg.final_time_s = 6500.0;
  ErkSettings es;
  es.method = ErkMethod::fehlberg8;
  es.dt_s = 0.125;
  ErkIntegrator truth_integ(capstone_body, es);
  const Recording truth = simulate_recorded(cfg, truth_integ);
  std::vector<double> errs;
  for (double h : {1.0, 0.5, 0.25}) {
    SplittingIntegrator s(capstone_body, settings(SplittingMethod::exact, h));
    Recording r;
    REQUIRE_NOTHROW(r = simulate_recorded(cfg, s));
    double e = 0;
    for (std::size_t i = 0; i < r.samples.size(); i += 10) e = std::max(e, attitude_diff(truth.samples[i].x.head<3>(), r.samples[i].x.head<3>()));
    errs.push_back(e);
  }
  INFO("errors " << errs[0] << ", " << errs[1] << ", " << errs[2]);
  // the triple jump of kick-drift-kick: the error falls 16x per halving (within 30 %); at h = 1 s
  // 1e-7 rad (measured 3.0e-8, where lp2 is 3.0e-5 and lp4 5.8e-8 off)
  CHECK(errs[0] < 1e-7);
  CHECK(errs[0] / errs[1] == Approx(16.0).epsilon(0.3));
  CHECK(errs[1] / errs[2] == Approx(16.0).epsilon(0.3));
}

TEST_CASE("splitting: Tasks 7-11 converge to the sampled-control solution as h falls", "[splitting][mission]") {
  // Truth: erk fehlberg8 at h = 1/8 s with the same 1 s hold (~1e-14 from RK4 at 1/64 s).
  ErkSettings es;
  es.method = ErkMethod::fehlberg8;
  es.dt_s = 0.125;
  ErkIntegrator truth_integ(capstone_body, es);
  for (const test::TaskCase& k : test::task_cases()) {
    const Recording truth = simulate_recorded(k.cfg, truth_integ);
    struct M {
      SplittingMethod m;
      double ratio;  // 2^order
    };
    // exact: with a torque, Yoshida's triple jump of kick - exact drift - kick: order 4
    for (const M& m : {M{SplittingMethod::lp2, 4}, M{SplittingMethod::lp4, 16}, M{SplittingMethod::exact, 16}}) {
      std::vector<double> errs;
      for (double h : {0.5, 0.25, 0.125}) {
        SplittingIntegrator s(capstone_body, settings(m.m, h));
        const Recording r = simulate_recorded(k.cfg, s);
        double e = 0;
        for (double t : k.times) e = std::max(e, attitude_diff(truth.at(t).x.head<3>(), r.at(t).x.head<3>()));
        errs.push_back(e);
      }
      INFO(k.name << " " << splitting_method_name(m.m) << ": errors " << errs[0] << ", " << errs[1] << ", " << errs[2]);
      if (k.cfg.law == ControlLaw::none && m.m == SplittingMethod::exact) {
        CHECK(errs[2] < 1e-12);  // torque-free: the exact flow, no kicks
        continue;
      }
      // the error falls by 2^order per halving (within 30 %)
      CHECK(errs[0] / errs[1] == Approx(m.ratio).epsilon(0.3));
      CHECK(errs[1] / errs[2] == Approx(m.ratio).epsilon(0.3));
    }
  }
}

TEST_CASE("splitting: a general inertia runs in its principal frame", "[splitting]") {
  // The capstone capstone_body with its axes turned by [C]: [B'N] = [C][BN], omega' = C omega. The
  // motion is the same, so [B'N](t) = [C][BN](t) to roundoff.
  const Mat3 C = mrp_to_dcm(Vec3(0.1, 0.2, -0.3));
  const RigidBody turned(C * capstone_inertia() * C.transpose());
  const State x0 = capstone_initial_state();
  const State x0t = make_state(dcm_to_mrp(C * mrp_to_dcm(x0.head<3>())), C * x0.tail<3>());
  for (SplittingMethod m : {SplittingMethod::lp2, SplittingMethod::lp4, SplittingMethod::exact}) {
    SplittingIntegrator a(capstone_body, settings(m, 1.0)), b(turned, settings(m, 1.0));
    a.reset(0.0, x0);
    b.reset(0.0, x0t);
    a.hold_input(Vec3(1e-3, -2e-3, 5e-4));  // with kicks: u turns with the axes
    b.hold_input(C * Vec3(1e-3, -2e-3, 5e-4));
    a.advance(300.0);
    b.advance(300.0);
    INFO(splitting_method_name(m));
    INFO("attitude difference " << max_abs_diff(mrp_to_dcm(b.state().head<3>()), C * mrp_to_dcm(a.state().head<3>())));
    // roundoff only (a frame mix-up, the bug this guards, is O(0.1)): lp2 and lp4 under 1e-12;
    // exact, three elliptic solutions a step, measured 1.0e-12 with clang 14 (under 1e-12 with
    // GCC 12): 1e-11
    CHECK(max_abs_diff(mrp_to_dcm(b.state().head<3>()), C * mrp_to_dcm(a.state().head<3>())) <
          (m == SplittingMethod::exact ? 1e-11 : 1e-12));
    INFO("omega difference " << max_abs_diff(b.state().tail<3>(), C * a.state().tail<3>()));
    // exact: three elliptic solutions a step (the triple jump with the torque), each from the
    // turned inertia's eigenvectors: measured 3e-14 rad/s after 300 steps
    CHECK(max_abs_diff(b.state().tail<3>(), C * a.state().tail<3>()) < (m == SplittingMethod::exact ? 1e-13 : 1e-14));
  }
}

TEST_CASE("splitting: the default axis order has the smallest energy error of the six", "[splitting]") {
  // Fasso (2003): the ordering changes the energy error. Measured on the capstone capstone_body, lp2 at
  // 1 s over 6500 s: from 2.8e-5 (min-max-mid) to 2.2e-4 (max-mid-min).
  double best = 1e300;
  std::string best_order;
  for (const char* axes : kOrders) {
    SplittingIntegrator s(capstone_body, settings(SplittingMethod::lp2, 1.0, axes));
    const double e = invariant_errors(s, 6500.0).first;
    if (e < best) best = e, best_order = axes;
  }
  CHECK(best_order == SplittingSettings{}.axis_order);
}

TEST_CASE("splitting: MRP switches as RK4's, sigma short, refusals", "[splitting][errors]") {
  Rk4Integrator rk(capstone_body, {0.25});
  rk.reset(0.0, capstone_initial_state());
  rk.advance(6500.0);
  for (SplittingMethod m : {SplittingMethod::lp4, SplittingMethod::exact}) {
    SplittingIntegrator s(capstone_body, settings(m, 0.5));
    s.reset(0.0, capstone_initial_state());
    double max_norm = 0;
    for (int k = 1; k <= 6500; ++k) {
      s.advance(k);
      max_norm = std::max(max_norm, s.state().head<3>().norm());
    }
    INFO(splitting_method_name(m));
    CHECK(s.stats().mrp_switches == rk.stats().mrp_switches);
    CHECK(max_norm <= 1.0);
  }
  CHECK_THROWS_WITH(SplittingIntegrator(capstone_body, settings(SplittingMethod::lp2, 1.0, "min-min-max")),
                    Catch::Contains("axis_order"));
  CHECK_THROWS_WITH(SplittingIntegrator(capstone_body, settings(SplittingMethod::lp2, -1.0)), Catch::Contains("splitting step"));
  SplittingIntegrator s(capstone_body, settings(SplittingMethod::lp2, 0.3));
  SimulationConfig cfg;
  cfg.final_time_s = 10;
  CHECK_THROWS_WITH(simulate_recorded(cfg, s), Catch::Contains("splitting step h (0.3 s) must divide the control period"));
  cfg.timing = ControlTiming::continuous;
  SplittingIntegrator s2(capstone_body, settings(SplittingMethod::lp2, 1.0));
  CHECK_THROWS_WITH(simulate_recorded(cfg, s2), Catch::Contains("sampled control only"));
}
