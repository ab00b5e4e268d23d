// Gains, the mode rules where the geometry puts them, and the sampled-control semantics.
#include <catch2/catch.hpp>

#include "helpers.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/integrators/cvode.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/simulation.hpp"

using namespace marsatt;
using marsatt::test::capstone_geometry;
using marsatt::test::max_abs_diff;

TEST_CASE("gains from the requirements", "[control]") {
  const GainReport g = design_gains(capstone_inertia(), {});
  // T_max = 2 I_max / P = 120 s with I_max = 10 -> P = 1/6; zeta(I_min = 5) = 1 -> K = P^2 / 5
  CHECK(g.gains.P == Approx(1.0 / 6.0).epsilon(1e-15));
  CHECK(g.gains.K == Approx(1.0 / 180.0).epsilon(1e-15));
  CHECK(g.decay_time_s.maxCoeff() == Approx(120.0).epsilon(1e-15));
  CHECK(g.decay_time_s.maxCoeff() <= 120.0 * (1 + 1e-15));
  CHECK(g.damping.maxCoeff() == Approx(1.0).epsilon(1e-15));
  CHECK(g.damping.minCoeff() == Approx(std::sqrt(0.5)).epsilon(1e-15));  // zeta(I = 10)
  // other requirements and a non-diagonal inertia: the principal inertias decide
  Mat3 I;
  I << 8, 1, 0, 1, 6, 0.5, 0, 0.5, 4;
  const GainReport h = design_gains(I, {90.0, 0.8});
  CHECK(h.decay_time_s.maxCoeff() == Approx(90.0).epsilon(1e-14));
  CHECK(h.damping.maxCoeff() == Approx(0.8).epsilon(1e-14));
  CHECK_THROWS_AS(design_gains(-Mat3::Identity(), {}), std::invalid_argument);
  CHECK_THROWS_AS(analyse_gains(capstone_inertia(), {0.0, 1.0}), std::invalid_argument);
}

namespace {

// Bisection for the zero of f between a and b (f(a), f(b) of opposite signs).
template <class F>
double bisect(F f, double a, double b) {
  const bool fa = f(a) > 0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) > 0) == fa ? a : b) = m;
  }
  return 0.5 * (a + b);
}
}  // namespace

TEST_CASE("the mission's mode timeline is where the geometry puts it", "[mission]") {
  // Independent: the sunlit boundary solves r_LMO . n2 = 0 in closed form on the orbit,
  // sin(Omega) cos(theta) + cos(Omega) cos(i) sin(theta) = 0; the cone edge by bisection.
  const CircularOrbit lmo = capstone_lmo();
  auto sunlit = [&](double t) { return lmo.position_N(t).y(); };
  auto cone = [&](double t) {
    const Vec3 a = lmo.position_N(t), b = capstone_gmo().position_N(t);
    return std::cos(deg_to_rad(35.0)) - a.dot(b) / (a.norm() * b.norm());  // > 0 outside
  };
  const double th_set = std::atan2(-std::sin(lmo.raan_rad()), std::cos(lmo.raan_rad()) * std::cos(lmo.inclination_rad()));
  // theta(t) = th_set + k pi: the first sunset after t = 0
  double t_set = (th_set - lmo.theta0_rad()) / lmo.rate_rad_s();
  while (t_set < 0) t_set += kPi / lmo.rate_rad_s();
  REQUIRE(std::abs(sunlit(t_set)) < 1e-6);
  REQUIRE(sunlit(t_set - 1) > 0);
  const double t_rise = t_set + kPi / lmo.rate_rad_s();
  const double t_in = bisect(cone, t_set + 1, 3500.0);
  const double t_out = bisect(cone, 3500.0, t_rise - 1);

  SimulationConfig cfg;
  Rk4Integrator rk(RigidBody(cfg.inertia_B), {});
  const Recording r = simulate_recorded(cfg, rk);
  // The mode is chosen at each control instant (every 1 s): the switch is the first instant
  // after the boundary.
  REQUIRE(r.mode_switches.size() == 5);
  CHECK(r.mode_switches[0].t == 0.0);
  CHECK(r.mode_switches[0].mode == Mode::sun);
  CHECK(r.mode_switches[1].mode == Mode::nadir);
  CHECK(r.mode_switches[1].t == std::ceil(t_set));
  CHECK(r.mode_switches[2].mode == Mode::gmo);
  CHECK(r.mode_switches[2].t == std::ceil(t_in));
  CHECK(r.mode_switches[3].mode == Mode::nadir);
  CHECK(r.mode_switches[3].t == std::ceil(t_out));
  CHECK(r.mode_switches[4].mode == Mode::sun);
  CHECK(r.mode_switches[4].t == std::ceil(t_rise));
  // and the pointing has converged in each mode before it ends (decay times <= 120 s)
  CHECK(r.at(1917).pointing_error_deg < 1e-3);
  CHECK(r.samples.back().pointing_error_deg < 1e-2);
}

TEST_CASE("sampled control holds u over each control period", "[mission]") {
  SimulationConfig cfg;
  cfg.final_time_s = 60.0;
  cfg.control_period_s = 2.0;  // hold over two seconds
  cfg.output_interval_s = 2.0;
  const RigidBody body(cfg.inertia_B);
  Rk4Integrator rk(body, {0.5});  // four RK4 steps per period, all with the same u
  const Recording r = simulate_recorded(cfg, rk);
  const double K = 1.0 / 180.0, P = 1.0 / 6.0;  // the published gains
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k) {
    const Sample& s = r.samples[k];
    // u at a control instant is the PD law written out, on the error against the reference
    // at that instant: [BR] = [BN][RN]^T, omega_BR = omega_BN - [BN] omega_RN
    const Mat3 BN = mrp_to_dcm(s.x.head<3>());
    const Reference ref = cfg.geometry.reference(s.mode, cfg.geometry.at(s.t));
    const Vec3 sigma_BR = mrp_short(dcm_to_mrp(BN * ref.dcm_RN.transpose()));
    const Vec3 omega_BR = s.x.tail<3>() - BN * ref.omega_RN_N;
    REQUIRE(max_abs_diff(s.u_B, -K * sigma_BR - P * omega_BR) < 1e-16);
    // the next sample is four RK4 steps with that u held, done by hand
    auto f = [&](double, const State& x) { return body.derivative(x, s.u_B); };
    State x = s.x;
    for (int i = 0; i < 4; ++i) x = test::rk4_by_hand(f, s.t + 0.5 * i, x, 0.5);
    if (x.head<3>().squaredNorm() > 1.0) x.head<3>() = -x.head<3>() / x.head<3>().squaredNorm();
    REQUIRE(max_abs_diff(r.samples[k + 1].x, x) < 1e-15);
  }
}

TEST_CASE("each sample records the reference it tracked, and the error is taken against it", "[mission]") {
  // The published frames of Tasks 3-5 at 330 s, recorded by runs pointing in that mode alone
  // (12 published digits: 1e-12 is one unit of the last digit).
  const double kDcmTol = 1e-12;
  struct Case {
    Mode mode;
    Mat3 dcm_RN;
  };
  for (const Case& c : {Case{Mode::sun, test::published::RsN()}, Case{Mode::nadir, test::published::RnN_330()},
                        Case{Mode::gmo, test::published::RcN_330()}}) {
    SimulationConfig cfg;
    cfg.fixed_mode = c.mode;
    cfg.final_time_s = 400.0;
    const RigidBody body(cfg.inertia_B);
    for (const ControlTiming timing : {ControlTiming::sampled, ControlTiming::continuous}) {
      cfg.timing = timing;
      Rk4Integrator rk(body, {1.0});
      const Recording r = simulate_recorded(cfg, rk);
      const Sample& s = r.at(330.0);
      INFO(mode_name(c.mode) << (timing == ControlTiming::sampled ? " sampled" : " continuous"));
      CHECK(max_abs_diff(s.ref.dcm_RN, c.dcm_RN) < kDcmTol);
      // sigma_B/R is [BN][RN]^T of the recorded frame, to rounding
      CHECK(max_abs_diff(mrp_to_dcm(s.error.sigma_BR), mrp_to_dcm(s.x.head<3>()) * s.ref.dcm_RN.transpose()) < 1e-14);
    }
  }
}

TEST_CASE("Tasks 8-11 with RK4 dt = 1 s against the converged solution of the same problem", "[mission]") {
  // RK4 at dt = 1/32 s with the same 1 s hold converges the sampled-control problem to ~1e-14
  // (the error scales as dt^4); dt = 1 s must then miss it by ~1e-9, as the course's numbers do.
  SimulationConfig cfg;
  const RigidBody body(cfg.inertia_B);
  Rk4Integrator coarse(body, {1.0}), fine(body, {1.0 / 32.0});
  for (Mode m : {Mode::sun, Mode::nadir, Mode::gmo}) {
    cfg.fixed_mode = m;
    cfg.final_time_s = 400;
    const Recording a = simulate_recorded(cfg, coarse), b = simulate_recorded(cfg, fine);
    double err = 0;
    for (double t : {15.0, 100.0, 200.0, 400.0}) err = std::max(err, max_abs_diff(a.at(t).x.head<3>(), b.at(t).x.head<3>()));
    INFO(mode_name(m) << " error " << err);
    CHECK(err < 3e-9);
    CHECK(err > 1e-11);  // it is a dt = 1 s solution, not the converged one
  }
}

TEST_CASE("pd_torque is the law u = -K sigma_BR - P omega_BR, component by component", "[control]") {
  const PdGains g{0.02, 0.3};
  const TrackingError e{Vec3(0.1, -0.2, 0.3), Vec3(-0.01, 0.02, 0.005)};
  const Vec3 u = pd_torque(g, e);
  CHECK(u[0] == -0.02 * 0.1 - 0.3 * -0.01);
  CHECK(u[1] == -0.02 * -0.2 - 0.3 * 0.02);
  CHECK(u[2] == -0.02 * 0.3 - 0.3 * 0.005);
}

TEST_CASE("closed loop: each axis decays with T_i = 2 I_i / P and damping zeta_i = P / sqrt(K I_i)", "[control][physics]") {
  // A small error about one principal axis i of the inertial sun frame, no rate: the motion is
  // a rotation about that axis, sigma_dot = (1 + s^2)/4 omega exactly, so with s << 1 the loop
  // is the linear oscillator 4 I_i s'' + 4 P s' + K s = 0 (O(s^3) terms dropped). Its exact
  // solution, written out here, shares nothing with the library: omega_n = sqrt(K / (4 I_i)),
  // zeta = P / sqrt(K I_i), and the envelope exp(-t / T_i) with T_i = 2 I_i / P.
  const double K = 1.0 / 180.0, P = 1.0 / 6.0, eps = 1e-4;
  const double I[] = {10.0, 5.0, 7.5};
  for (int axis = 0; axis < 3; ++axis) {
    SimulationConfig cfg;
    cfg.fixed_mode = Mode::sun;
    cfg.timing = ControlTiming::continuous;  // the law inside the RHS: no zero-order hold
    cfg.final_time_s = 400.0;
    cfg.output_interval_s = 10.0;
    const Mat3 RsN = test::published::RsN();
    const Vec3 sigma_BR0 = eps * Vec3::Unit(axis);
    cfg.x0 = make_state(dcm_to_mrp(mrp_to_dcm(sigma_BR0) * RsN), Vec3::Zero());
    const RigidBody body(cfg.inertia_B);
    CvodeSettings cs;
    cs.rtol = 1e-12;
    CvodeIntegrator cv(body, cs);
    const Recording r = simulate_recorded(cfg, cv);
    const double wn = std::sqrt(K / (4 * I[axis])), zeta = P / std::sqrt(K * I[axis]);
    auto s_exact = [&](double t) {
      if (std::abs(zeta - 1.0) < 1e-12) return eps * (1 + wn * t) * std::exp(-wn * t);
      const double wd = wn * std::sqrt(1 - zeta * zeta);
      return eps * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    };
    double worst = 0;
    for (const Sample& s : r.samples) {
      worst = std::max(worst, std::abs(s.error.sigma_BR[axis] - s_exact(s.t)));
      // the other axes stay untouched (a pure single-axis motion) up to rounding (measured 8e-15)
      CHECK(std::abs(s.error.sigma_BR[(axis + 1) % 3]) < 1e-13);  // rounding of the DCM products at the 180-degree sun frame
    }
    INFO("axis " << axis << ": T = " << 2 * I[axis] / P << " s, zeta = " << zeta << ", worst " << worst);
    // dropped terms: s^3 / s ~ eps^2 = 1e-8 relative; CVODE at 1e-12: far below
    CHECK(worst < 1e-6 * eps);
    // and the designed decay: after 3 T_i the error is within exp(-3) (1 + zeta-dependent) of eps
    CHECK(std::abs(r.at(std::round(3 * 2 * I[axis] / P / 10) * 10).error.sigma_BR[axis]) < 0.2 * eps);
  }
}
