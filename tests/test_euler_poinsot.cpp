// The exact torque-free solution: the spec's table, Euler's equations, the invariants, and
// agreement with tight-tolerance CVODE for other inertias and both polhode families.
#include <catch2/catch.hpp>

#include "helpers.hpp"
#include "marsatt/integrators/cvode.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/kinematics.hpp"

using namespace marsatt;
using marsatt::test::max_abs_diff;

TEST_CASE("exact solution: the values of the spec's table", "[exact]") {
  const EulerPoinsot ep(capstone_inertia(), capstone_initial_state());
  CHECK(ep.modulus_squared() == Approx(0.841240194247291).epsilon(1e-14));
  CHECK(ep.omega_period_s() == Approx(512.742576).epsilon(1e-9));  // 9 digits published
  CHECK_FALSE(ep.circles_max_axis());  // H^2 / 2T = 7.284 < 7.5: around the minimum axis
  // 14 published digits of omega, 15 of sigma; the evaluation is good to ~1e-15 per step of
  // the elliptic functions, and the growth of rounding over 13 periods allows 1e-13 at 6500 s.
  const State x500 = ep.state(500.0);
  CHECK(max_abs_diff(x500.tail<3>(), Vec3(1.3789720528718e-02, 2.6532410238116e-02, -4.2185041406939e-02)) < 1e-15);
  CHECK(max_abs_diff(x500.head<3>(), Vec3(0.137659322808181, 0.560270254161896, -0.032172825425594)) < 1e-14);
  const State x6500 = ep.state(6500.0);
  CHECK(max_abs_diff(x6500.tail<3>(), Vec3(-2.4533609859941e-02, 3.9082630848537e-02, -2.6107471417957e-02)) < 1e-14);
  CHECK(max_abs_diff(x6500.head<3>(), Vec3(0.097444847439192, 0.152432989448707, -0.027537033869372)) < 1e-13);
  CHECK(max_abs_diff(ep.state(0.0), capstone_initial_state()) < 1e-15);
}

namespace {
// Residuals of Euler's equations and of the DCM kinematics, by central differences (h = 1e-3 s:
// truncation ~|omega|^3 h^2 ~ 1e-11, rounding 1e-16 / h ~ 1e-13).
void check_residuals(const Mat3& inertia, const State& x0) {
  const EulerPoinsot ep(inertia, x0);
  const RigidBody body(inertia);
  const double h = 1e-3;
  for (double t : {0.0, 37.0, 400.0, 2345.6, 9000.0}) {
    const Vec3 w = ep.omega_B(t);
    const Vec3 wdot = (ep.omega_B(t + h) - ep.omega_B(t - h)) / (2 * h);
    CHECK(max_abs_diff(inertia * wdot, -w.cross(inertia * w)) < 1e-10);
    const Mat3 c = ep.dcm_BN(t);
    const Mat3 cdot = (ep.dcm_BN(t + h) - ep.dcm_BN(t - h)) / (2 * h);
    CHECK(max_abs_diff(cdot, -tilde(w) * c) < 1e-9);
    const State x = ep.state(t);
    CHECK(body.kinetic_energy(x) == Approx(body.kinetic_energy(x0)).epsilon(1e-13));
    CHECK(max_abs_diff(body.momentum_N(x), body.momentum_N(x0)) < 1e-13);
  }
}
}  // namespace

TEST_CASE("exact solution satisfies Euler's equations and keeps T and N_H", "[exact]") {
  check_residuals(capstone_inertia(), capstone_initial_state());
}

TEST_CASE("exact solution: other inertia orderings and both polhode families", "[exact]") {
  const State x0 = capstone_initial_state();
  struct Case {
    Vec3 inertia;
    Vec3 omega;
  };
  const Case cases[] = {
      {{5.0, 10.0, 7.5}, x0.tail<3>()},
      {{7.5, 5.0, 10.0}, x0.tail<3>()},
      {{10.0, 5.0, 7.5}, {0.05, 0.01, -0.012}},  // mostly about the maximum axis
      {{3.0, 4.0, 9.0}, {0.01, -0.02, 0.06}},
      {{3.0, 4.0, 9.0}, {0.06, -0.02, 0.01}},
  };
  int max_family = 0;
  for (const Case& c : cases) {
    INFO("inertia " << c.inertia.transpose());
    const Mat3 I = c.inertia.asDiagonal();
    const State x = make_state(x0.head<3>(), c.omega);
    const EulerPoinsot ep(I, x);
    // the family from the invariants: H^2 / 2T above the middle moment circles the maximum axis
    const Vec3 Iw = c.inertia.cwiseProduct(c.omega);
    const double mid = std::max(std::min(c.inertia[0], c.inertia[1]), std::min(std::max(c.inertia[0], c.inertia[1]), c.inertia[2]));
    CHECK(ep.circles_max_axis() == (Iw.squaredNorm() / c.omega.dot(Iw) > mid));
    max_family += ep.circles_max_axis();
    check_residuals(I, x);
    CvodeSettings s;
    s.rtol = 1e-12;
    CvodeIntegrator cv(RigidBody(I), s);
    cv.reset(0.0, x);
    cv.advance(3000.0);
    // CVODE at rtol 1e-12 over 3000 s: its global error, measured 2e-9 rad at most (the fastest
    // spin, ~30 periods); a wrong sign or phase anywhere in the solution gives O(1).
    const double angle = mrp_principal_angle(sub_mrp(cv.state().head<3>(), ep.state(3000.0).head<3>()));
    const double domega = max_abs_diff(cv.state().tail<3>(), ep.omega_B(3000.0));
    INFO("angle " << angle << " domega " << domega);
    CHECK(angle < 1e-8);
    CHECK(domega < 1e-9);
  }
  CHECK(max_family >= 2);  // both polhode families were exercised
  CHECK(max_family < 5);
}

TEST_CASE("exact solution: a non-diagonal inertia", "[exact]") {
  const Mat3 R = mrp_to_dcm(Vec3(0.1, -0.2, 0.3));
  const Mat3 I = R.transpose() * Vec3(10.0, 5.0, 7.5).asDiagonal() * R;
  check_residuals(I, capstone_initial_state());
}

TEST_CASE("exact solution: clear errors where it does not apply", "[exact][errors]") {
  // on the separatrix: H^2 / 2T equal to the middle moment (rotation about the middle axis)
  CHECK_THROWS_WITH(EulerPoinsot(capstone_inertia(), make_state(Vec3::Zero(), Vec3(0.0, 0.0, 0.1))),
                    Catch::Contains("separatrix"));
  CHECK_THROWS_WITH(EulerPoinsot(Vec3(5.0, 5.0, 7.5).asDiagonal(), capstone_initial_state()),
                    Catch::Contains("distinct"));
  CHECK_THROWS_WITH(EulerPoinsot(capstone_inertia(), make_state(Vec3::Zero(), Vec3(0.1, 0.0, 0.0))),
                    Catch::Contains("pure spin"));
}
