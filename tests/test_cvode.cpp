// The CVODE adapter: accuracy against RK4 and the converged sampled-control solution, its
// statistics across ReInit, its events and its failure paths.
#include <catch2/catch.hpp>

#include "helpers.hpp"
#include "marsatt/integrators/cvode.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/simulation.hpp"

using namespace marsatt;
using marsatt::test::max_abs_diff;

namespace {
const RigidBody body(capstone_inertia());
CvodeSettings tight(double rtol = 1e-12) {
  CvodeSettings s;
  s.rtol = rtol;
  return s;
}
double attitude_diff(const Vec3& a, const Vec3& b) { return mrp_principal_angle(sub_mrp(a, b)); }
}  // namespace

TEST_CASE("CVODE agrees with RK4 at a small step", "[cvode]") {
  Rk4Integrator rk(body, {0.05});
  CvodeIntegrator cv(body, tight());
  for (Integrator* i : {static_cast<Integrator*>(&rk), static_cast<Integrator*>(&cv)}) {
    i->reset(0.0, capstone_initial_state());
    i->advance(500.0);
  }
  // RK4 at 0.05 s is ~1e-8 / 20^4 ~ 1e-13 off; CVODE at rtol 1e-12 ~1e-11
  CHECK(attitude_diff(rk.state().head<3>(), cv.state().head<3>()) < 1e-10);
  CHECK(max_abs_diff(rk.state().tail<3>(), cv.state().tail<3>()) < 1e-12);
  // and both are on the exact Euler-Poinsot state of the spec at 500 s
  CHECK(max_abs_diff(cv.state().head<3>(), Vec3(0.137659322808181, 0.560270254161896, -0.032172825425594)) < 1e-10);
}

TEST_CASE("tight CVODE against the converged sampled-control solution, Tasks 7-11", "[cvode][mission]") {
  // Truth: RK4 at dt = 1/64 s with the same 1 s hold (error ~1e-9 / 64^4 ~ 1e-16).
  // The target: rtol 1e-12 with default atol within 1e-10 of it; RK4 at 1 s misses by ~1e-9.
  Rk4Integrator fine(body, {1.0 / 64.0});
  CvodeIntegrator cv(body, tight());
  for (const test::TaskCase& k : test::task_cases()) {
    const SimulationResult a = simulate(k.cfg, fine), b = simulate(k.cfg, cv);
    double err = 0;
    for (double t : k.times) err = std::max(err, max_abs_diff(a.at(t).x.head<3>(), b.at(t).x.head<3>()));
    INFO(k.name << ": max |sigma error| " << err);
    CHECK(err < 1e-10);
    if (k.cfg.law == ControlLaw::constant) CHECK(b.stats.restarts == b.stats.mrp_switches);  // u never changes
  }
}

TEST_CASE("statistics stay right across ReInit", "[cvode]") {
  CvodeIntegrator one(body, tight(1e-10)), pieces(body, tight(1e-10));
  one.reset(0.0, capstone_initial_state());
  one.advance(100.0);
  pieces.reset(0.0, capstone_initial_state());
  for (int k = 1; k <= 100; ++k) {
    pieces.hold_input(Vec3::Zero());  // the same input: no restart
    pieces.advance(k);
  }
  CHECK(pieces.stats().restarts == pieces.stats().mrp_switches);  // only the switches restart
  // stopping at every second shortens steps, so the counts differ, but the answers agree
  CHECK(max_abs_diff(one.state(), pieces.state()) < 1e-9);
  CHECK(pieces.stats().steps >= one.stats().steps);

  // Alternating inputs force a restart per second; the totals keep growing through each ReInit.
  CvodeIntegrator alt(body, tight(1e-10));
  alt.reset(0.0, capstone_initial_state());
  long long last_steps = 0, last_rhs = 0;
  for (int k = 1; k <= 50; ++k) {
    alt.hold_input(Vec3(k % 2 ? 1e-3 : -1e-3, 0.0, 0.0));
    alt.advance(k);
    REQUIRE(alt.stats().steps > last_steps);
    REQUIRE(alt.stats().rhs_evals > last_rhs);
    last_steps = alt.stats().steps;
    last_rhs = alt.stats().rhs_evals;
  }
  CHECK(alt.stats().restarts == 49 + alt.stats().mrp_switches);  // the first input needs none
  CHECK(alt.stats().rhs_evals >= 2 * alt.stats().steps);  // each step: a prediction + iterations
  alt.reset(0.0, capstone_initial_state());
  CHECK(alt.stats().steps == 0);
  CHECK(alt.stats().rhs_evals == 0);
  CHECK(alt.stats().restarts == 0);
}

TEST_CASE("MRP switching as an event: as many switches as RK4, none re-triggered", "[cvode][events]") {
  Rk4Integrator rk(body, {1.0});
  CvodeIntegrator cv(body, tight(1e-10));
  rk.reset(0.0, capstone_initial_state());
  cv.reset(0.0, capstone_initial_state());
  double max_norm = 0.0;
  long long switches_seen = 0;
  for (int k = 1; k <= 6500; ++k) {
    cv.advance(k);
    max_norm = std::max(max_norm, cv.state().head<3>().norm());
    switches_seen = cv.stats().mrp_switches;
  }
  rk.advance(6500.0);
  CHECK(switches_seen == rk.stats().mrp_switches);
  CHECK(rk.stats().mrp_switches > 10);  // the motion crosses |sigma| = 1 many times
  CHECK(cv.stats().root_events == cv.stats().mrp_switches);  // each root is a real switch
  // switched exactly at |sigma| = 1, so never beyond it (root tolerance ~1e-12)
  CHECK(max_norm < 1.0 + 1e-9);
}

TEST_CASE("the unswitched set stays available for studies", "[cvode][events]") {
  CvodeSettings s = tight(1e-10);
  s.switch_mrp = false;
  CvodeIntegrator raw(body, s), sw(body, tight(1e-10));
  raw.reset(0.0, capstone_initial_state());
  sw.reset(0.0, capstone_initial_state());
  double max_norm = 0.0;
  for (int k = 1; k <= 150; ++k) {
    raw.advance(k);
    sw.advance(k);
    max_norm = std::max(max_norm, raw.state().head<3>().norm());
  }
  CHECK(raw.stats().mrp_switches == 0);
  CHECK(max_norm > 1.0);
  // the same attitude either way
  CHECK(max_abs_diff(mrp_to_dcm(raw.state().head<3>()), mrp_to_dcm(sw.state().head<3>())) < 1e-8);
}

TEST_CASE("BDF with Newton agrees with Adams, with and without the analytic Jacobian", "[cvode]") {
  CvodeSettings bdf = tight(1e-11);
  bdf.method = CvodeMethod::bdf;
  CvodeSettings bdf_dq = bdf;
  bdf_dq.analytic_jacobian = false;
  CvodeIntegrator a(body, tight(1e-11)), b(body, bdf), c(body, bdf_dq);
  for (CvodeIntegrator* i : {&a, &b, &c}) {
    i->reset(0.0, capstone_initial_state());
    i->advance(300.0);
  }
  // BDF at order <= 5 is less accurate per tolerance than Adams: 1e-8 is well above both errors
  CHECK(attitude_diff(a.state().head<3>(), b.state().head<3>()) < 1e-8);
  CHECK(attitude_diff(b.state().head<3>(), c.state().head<3>()) < 1e-8);
}

TEST_CASE("continuous control: mode changes are located events", "[cvode][events]") {
  SimulationConfig cfg;
  cfg.timing = ControlTiming::continuous;
  cfg.final_time_s = 2500;
  cfg.output_interval_s = 10;
  CvodeIntegrator cv(body, tight(1e-11));
  Rk4Integrator rk(body, {0.02});
  const SimulationResult a = simulate(cfg, cv), b = simulate(cfg, rk);
  REQUIRE(a.mode_switches.size() >= 2);
  // sunset located by the root finder: r_LMO . n2 = 0 there to the root tolerance
  const double t_set = a.mode_switches[1].t;
  CHECK(std::abs(cfg.geometry.lmo.position_N(t_set).y()) < 1e-6);  // km; |r| ~ 4000 km
  CHECK(a.mode_switches[1].mode == Mode::nadir);
  // RK4 with the law in its stages switches after the step that crosses: within one step
  CHECK(std::abs(b.mode_switches[1].t - t_set) <= 0.02 + 1e-9);
  // both solve the same continuous problem (RK4's error here is dominated by the step that
  // straddles each discontinuity)
  CHECK(attitude_diff(a.samples.back().x.head<3>(), b.samples.back().x.head<3>()) < 1e-5);
  CHECK(a.at(1900).pointing_error_deg < 1e-3);  // converged on the sun before sunset
}

TEST_CASE("failure paths give clear exceptions", "[cvode][errors]") {
  auto bad = [](auto mutate) {
    CvodeSettings s;
    mutate(s);
    return s;
  };
  CHECK_THROWS_WITH(CvodeIntegrator(body, bad([](CvodeSettings& s) { s.rtol = 0.0; })), Catch::Contains("rtol"));
  CHECK_THROWS_WITH(CvodeIntegrator(body, bad([](CvodeSettings& s) { s.rtol = 1e-16; })), Catch::Contains("rtol"));
  CHECK_THROWS_WITH(CvodeIntegrator(body, bad([](CvodeSettings& s) { s.atol_omega = -1.0; })),
                    Catch::Contains("atol_omega"));
  CHECK_THROWS_WITH(CvodeIntegrator(body, bad([](CvodeSettings& s) { s.max_order = 13; })), Catch::Contains("max_order"));
  CHECK_THROWS_WITH(CvodeIntegrator(body, bad([](CvodeSettings& s) {
                      s.method = CvodeMethod::bdf;
                      s.max_order = 6;
                    })),
                    Catch::Contains("max_order"));
  CHECK_THROWS_WITH(CvodeIntegrator(body, bad([](CvodeSettings& s) { s.max_steps = 0; })), Catch::Contains("max_steps"));

  // too much work: the flag's name and the time
  CvodeSettings few = tight();
  few.max_steps = 20;
  CvodeIntegrator cv(body, few);
  cv.reset(0.0, capstone_initial_state());
  try {
    cv.advance(6500.0);
    FAIL("expected CV_TOO_MUCH_WORK");
  } catch (const CvodeError& e) {
    CHECK(e.flag_name() == "CV_TOO_MUCH_WORK");
    CHECK(e.time() > 0.0);
    CHECK(e.time() < 6500.0);
    CHECK_THAT(e.what(), Catch::Contains("CV_TOO_MUCH_WORK") && Catch::Contains("t = "));
  }

  // an exception inside the RHS is latched and rethrown after CVode returns
  struct Throwing final : ContinuousLaw {
    Vec3 torque(double t, const State&) const override {
      if (t > 3.0) throw std::domain_error("torque model failed");
      return Vec3::Zero();
    }
    int num_events() const override { return 0; }
    void event_functions(double, const State&, double*) const override {}
    void update(double, const State&) override {}
  } law;
  CvodeIntegrator cv2(body, tight(1e-8));
  cv2.reset(0.0, capstone_initial_state());
  cv2.set_law(&law);
  CHECK_THROWS_MATCHES(cv2.advance(10.0), std::domain_error, Catch::Message("torque model failed"));
  // the integrator stays usable afterwards
  cv2.set_law(nullptr);
  cv2.reset(0.0, capstone_initial_state());
  cv2.advance(10.0);
  CHECK(cv2.time() == 10.0);
}
