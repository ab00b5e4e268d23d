// Task 7, the RK4 conventions, its order and its energy drift.
#include <catch2/catch.hpp>

#include "helpers.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/simulation.hpp"

using namespace marsatt;
using marsatt::test::capstone_body;
using marsatt::test::max_abs_diff;

namespace {

State propagate(double tf, double dt, const Vec3& u = Vec3::Zero()) {
  Rk4Integrator rk(capstone_body, {dt});
  rk.reset(0.0, capstone_initial_state());
  rk.hold_input(u);
  rk.advance(tf);
  return rk.state();
}

// The exact torque-free state at 500 s (capstone.md, Euler-Poinsot).
const Vec3 kExactOmega500(1.3789720528718e-02, 2.6532410238116e-02, -4.2185041406939e-02);
const Vec3 kExactSigma500(0.137659322808181, 0.560270254161896, -0.032172825425594);
}  // namespace

TEST_CASE("Task 7: torque-free RK4 at dt = 1 s", "[published]") {
  const State x = propagate(500.0, 1.0);
  // 12 published digits; the values are O(0.1-0.5)
  CHECK(max_abs_diff(capstone_body.momentum_B(x), Vec3(0.137897204388, 0.132662050721, -0.316387811132)) < 2e-12);
  CHECK(capstone_body.kinetic_energy(x) == Approx(0.00938412038792359).epsilon(1e-13));
  CHECK(max_abs_diff(x.head<3>(), Vec3(0.137659318517, 0.560270243755, -0.0321728207059)) < 2e-12);
  CHECK(max_abs_diff(capstone_body.momentum_N(x), Vec3(-0.26412649879, 0.252781849536, 0.0552687515227)) < 2e-12);
}

TEST_CASE("Task 7: constant torque held for 100 s", "[published]") {
  const State x = propagate(100.0, 1.0, Vec3(0.01, -0.01, 0.02));
  CHECK(max_abs_diff(x.head<3>(), Vec3(-0.226861107827, -0.641386011151, 0.242549803685)) < 2e-12);
}

TEST_CASE("the MRP switch is never made inside the RK4 stages", "[rk4]") {
  // The mistake, written here on purpose: switch each stage's state when |sigma| > 1.
  auto f = [](double, const State& x) { return capstone_body.derivative(x, Vec3::Zero()); };
  auto stage_switch = [](State x) {
    if (x.head<3>().norm() > 1.0) x.head<3>() = mrp_shadow(x.head<3>());
    return x;
  };
  State wrong = capstone_initial_state();
  for (int i = 0; i < 500; ++i) {
    const State k1 = f(0, wrong);
    const State k2 = f(0, stage_switch(wrong + 0.5 * k1));
    const State k3 = f(0, stage_switch(wrong + 0.5 * k2));
    const State k4 = f(0, stage_switch(wrong + k3));
    wrong = stage_switch(wrong + (k1 + 2 * k2 + 2 * k3 + k4) / 6.0);
  }
  // The test's own mistake reproduces the known false orientation (4 published digits)...
  REQUIRE(max_abs_diff(wrong.head<3>(), Vec3(0.1577, 0.5626, -0.0095)) < 1e-4);
  // ...and the integrator is far from it and on the published answer.
  const State x = propagate(500.0, 1.0);
  CHECK(max_abs_diff(x.head<3>(), wrong.head<3>()) > 1e-2);
  CHECK(max_abs_diff(x.head<3>(), Vec3(0.137659318517, 0.560270243755, -0.0321728207059)) < 2e-12);
}

TEST_CASE("RK4 is fourth order: the error falls ~16x when dt halves", "[rk4]") {
  double prev = 0.0;
  for (double dt : {2.0, 1.0, 0.5, 0.25}) {
    const State x = propagate(500.0, dt);
    const double err = std::max(max_abs_diff(x.head<3>(), kExactSigma500), max_abs_diff(x.tail<3>(), kExactOmega500));
    if (prev > 0.0) {
      INFO("dt = " << dt << ", error " << err << ", ratio " << prev / err);
      // asymptotic ratio 2^4 = 16; at these steps higher-order terms move it by a few percent
      CHECK(prev / err > 14.0);
      CHECK(prev / err < 18.0);
    }
    prev = err;
  }
}

TEST_CASE("the last RK4 step is clipped to the final time", "[rk4]") {
  Rk4Integrator rk(capstone_body, {1.0});
  rk.reset(0.0, capstone_initial_state());
  rk.advance(10.5);
  CHECK(rk.time() == 10.5);
  CHECK(rk.stats().steps == 11);
  CHECK(rk.stats().rhs_evals == 44);
  // equal to ten steps of 1 s and one of 0.5 s done by hand (rounded differently: a few ulps)
  auto f = [](double, const State& x) { return capstone_body.derivative(x, Vec3::Zero()); };
  State x = capstone_initial_state();
  for (int i = 0; i < 10; ++i) x = test::rk4_by_hand(f, i, x, 1.0);
  x = test::rk4_by_hand(f, 10.0, x, 0.5);
  CHECK(max_abs_diff(rk.state(), x) < 1e-15);
}

TEST_CASE("torque-free RK4 dt = 1 s over 6500 s: the energy loss", "[rk4][invariants]") {
  Rk4Integrator rk(capstone_body, {1.0});
  const State x0 = capstone_initial_state();
  rk.reset(0.0, x0);
  rk.advance(6500.0);
  const double loss = (capstone_body.kinetic_energy(x0) - capstone_body.kinetic_energy(rk.state())) / capstone_body.kinetic_energy(x0);
  // RK4 is dissipative here: measured 1.4e-9 of T over 6500 s (docs/results.md). The band
  // admits rounding and nothing else: a wrong stage weight or a switch in the stages moves it by
  // orders of magnitude.
  CHECK(loss > 1.3e-9);
  CHECK(loss < 1.5e-9);
  // |H| is kept to the same order, and the switches happened (|sigma| crosses 1 in this motion)
  CHECK(std::abs(capstone_body.momentum_N(rk.state()).norm() / capstone_body.momentum_N(x0).norm() - 1.0) < 2e-9);
  CHECK(rk.stats().mrp_switches > 0);
  CHECK(rk.state().head<3>().norm() <= 1.0);
}

TEST_CASE("analytic Jacobian against central differences, principal and general inertia", "[dynamics]") {
  const State x = make_state(Vec3(0.3, -0.2, 0.5), Vec3(0.02, -0.03, 0.01));
  const Mat3 C = mrp_to_dcm(Vec3(0.1, 0.2, -0.3));
  const RigidBody turned(C * capstone_inertia() * C.transpose());  // a full (non-diagonal) [I]
  for (const RigidBody* b : {&capstone_body, &turned}) {
    const Mat6 j = b->jacobian(x);
    const double h = 1e-6;
    for (int c = 0; c < 6; ++c) {
      State e = State::Zero();
      e[c] = h;
      const State col = (b->derivative(x + e, Vec3::Zero()) - b->derivative(x - e, Vec3::Zero())) / (2 * h);
      // truncation O(h^2) ~ 1e-12, rounding eps/h ~ 1e-10 times |f| ~ 1e-2
      INFO((b == &capstone_body ? "principal" : "general") << " inertia, column " << c);
      CHECK(max_abs_diff(col, j.col(c)) < 1e-10);
    }
  }
}

TEST_CASE("the right-hand side is Euler's equations and the MRP kinematics, any inertia", "[dynamics]") {
  // Written out component by component here, independently of the library's vector form; the
  // diagonal inertia takes the principal-axis path, the rotated one the general path.
  const State x = make_state(Vec3(0.3, -0.2, 0.5), Vec3(0.02, -0.03, 0.01));
  const Vec3 u(0.01, -0.01, 0.02);
  const Vec3 s = x.head<3>(), w = x.tail<3>();
  const double ss = s.squaredNorm(), sw = s.dot(w);
  Vec3 sigma_dot;
  sigma_dot << (1 - ss) * w[0] + 2 * (s[1] * w[2] - s[2] * w[1]) + 2 * sw * s[0],
      (1 - ss) * w[1] + 2 * (s[2] * w[0] - s[0] * w[2]) + 2 * sw * s[1],
      (1 - ss) * w[2] + 2 * (s[0] * w[1] - s[1] * w[0]) + 2 * sw * s[2];
  sigma_dot *= 0.25;
  const double I1 = 10, I2 = 5, I3 = 7.5;
  const Vec3 omega_dot((u[0] - (I3 - I2) * w[1] * w[2]) / I1, (u[1] - (I1 - I3) * w[2] * w[0]) / I2,
                       (u[2] - (I2 - I1) * w[0] * w[1]) / I3);
  const State principal = capstone_body.derivative(x, u);
  // a few ulps of |x_dot| ~ 1e-2 apart: the two forms round differently
  CHECK(max_abs_diff(principal.head<3>(), sigma_dot) < 1e-17);
  CHECK(max_abs_diff(principal.tail<3>(), omega_dot) < 1e-17);

  // The same capstone_body in axes turned by [C]: I' = C I C^T, omega' = C omega, u' = C u, and the
  // rate rotates with them (the MRP part uses the rotated rate as it is).
  const Mat3 C = mrp_to_dcm(Vec3(0.1, 0.2, -0.3));
  const RigidBody turned(C * capstone_inertia() * C.transpose());
  const State xt = make_state(s, C * w);
  const State general = turned.derivative(xt, C * u);
  // [I]^-1 of a full matrix: conditioning 2, so a few ulps more than above
  CHECK(max_abs_diff(general.tail<3>(), C * omega_dot) < 1e-16);
  // and the MRP kinematics on the general path, written out for the turned rate
  const Vec3 wt = C * w;
  const double swt = s.dot(wt);
  Vec3 sigma_dot_t;
  sigma_dot_t << (1 - ss) * wt[0] + 2 * (s[1] * wt[2] - s[2] * wt[1]) + 2 * swt * s[0],
      (1 - ss) * wt[1] + 2 * (s[2] * wt[0] - s[0] * wt[2]) + 2 * swt * s[1],
      (1 - ss) * wt[2] + 2 * (s[0] * wt[1] - s[1] * wt[0]) + 2 * swt * s[2];
  CHECK(max_abs_diff(general.head<3>(), 0.25 * sigma_dot_t) < 1e-17);
}

TEST_CASE("RK4 reports the largest rotation per step, max |omega| dt", "[rk4]") {
  // A spin about a principal axis keeps omega constant (Euler's equations), so the figure is
  // exactly |omega| dt; a tumbling capstone_body gives the largest |omega| at a step start times dt.
  Rk4Integrator rk(capstone_body, {0.5});
  rk.reset(0.0, make_state(Vec3(0.1, 0.0, 0.0), Vec3(0.2, 0.0, 0.0)));
  rk.advance(100.0);
  CHECK(rk.stats().max_step_rotation_rad == Approx(0.1).epsilon(1e-14));
  rk.reset(0.0, capstone_initial_state());
  CHECK(rk.stats().max_step_rotation_rad == 0.0);  // reset clears it
  rk.advance(10.0);
  // |omega| of the capstone's initial state is 0.0521 rad/s; torque-free, it stays within the
  // energy-momentum bounds, so the per-step figure at dt = 0.5 s is ~0.026 rad
  CHECK(rk.stats().max_step_rotation_rad == Approx(0.5 * capstone_initial_state().tail<3>().norm()).epsilon(1e-2));
}
