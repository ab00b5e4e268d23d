// Tasks 1-6 against the published answers (capstone.md), and the frame rates against
// differences of the frames themselves.
#include <catch2/catch.hpp>

#include "helpers.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/mission.hpp"
#include "marsatt/tracking.hpp"
#include "marsatt/dynamics.hpp"

using namespace marsatt;
using marsatt::test::capstone_geometry;
using marsatt::test::max_abs_diff;

namespace {
Mat3 rows(std::initializer_list<double> v) {
  Mat3 m;
  auto it = v.begin();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = *it++;
  return m;
}
// The published answers carry 12 significant digits: tolerances are a few units of the last digit.
constexpr double kDcmTol = 5e-12;
}  // namespace

TEST_CASE("Task 1: orbit positions and velocities", "[published]") {
  // 12 significant digits of ~4000 km: 1e-8 km resolution; 1e-7 km allows rounding of the last digit.
  CHECK(max_abs_diff(capstone_geometry.lmo.position_N(450), Vec3(-669.285544053, 3227.49815465, 1883.18109548)) < 1e-7);
  CHECK(max_abs_diff(capstone_geometry.lmo.velocity_N(450), Vec3(-3.25596543774, -0.797787140374, 0.210115705222)) < 1e-11);
  CHECK(max_abs_diff(capstone_geometry.gmo.position_N(1150), Vec3(-5399.1494993, -19697.6427606, 0.0)) < 1e-7);
  CHECK(max_abs_diff(capstone_geometry.gmo.velocity_N(1150), Vec3(1.39656878102, -0.382801319245, 0.0)) < 1e-11);
}

TEST_CASE("Task 2: Hill frame [HN](300 s)", "[published]") {
  const Mat3 expect = rows({-0.046477483694, 0.874147914363, 0.483430726499, -0.984172443680, -0.122922204766,
                            0.127650823249, 0.171010071663, -0.469846310393, 0.866025403784});
  CHECK(max_abs_diff(capstone_geometry.lmo.dcm_HN(300), expect) < kDcmTol);
}

TEST_CASE("Task 3: sun frame", "[published]") {
  const Reference r = sun_reference();
  CHECK(max_abs_diff(r.dcm_RN, test::published::RsN()) == 0.0);
  CHECK(r.omega_RN_N.norm() == 0.0);
  CHECK(std::abs(r.dcm_RN.determinant() - 1.0) < 1e-15);  // a proper rotation
}

TEST_CASE("Task 4: nadir frame at 330 s", "[published]") {
  const Reference r = capstone_geometry.reference(Mode::nadir, capstone_geometry.at(330));
  CHECK(max_abs_diff(r.dcm_RN, test::published::RnN_330()) < kDcmTol);
  // rates ~1e-4 with 12 digits: 1e-15 resolution
  CHECK(max_abs_diff(r.omega_RN_N, Vec3(1.51309198377e-4, -4.15718605897e-4, 7.66256679192e-4)) < 2e-15);
}

TEST_CASE("Task 5: GMO frame at 330 s", "[published]") {
  const Reference r = capstone_geometry.reference(Mode::gmo, capstone_geometry.at(330));
  CHECK(max_abs_diff(r.dcm_RN, test::published::RcN_330()) < kDcmTol);
  // The published rate came from finite differences of [RcN] (the report's route): it differs
  // from the closed form by 2.1e-13 rad/s on a 1.9e-4 rad/s rate, the size of a difference
  // quotient's error (the closed form is checked against converging differences below).
  CHECK(max_abs_diff(r.omega_RN_N, Vec3(1.97829209179e-5, -5.46542216094e-6, 1.91300087444e-4)) < 4e-13);
  // -r1 must point at the GMO (the erratum: dr = r_GMO - r_LMO)
  const MissionGeometry::At g = capstone_geometry.at(330);
  CHECK((-r.dcm_RN.row(0).transpose()).dot((g.gmo.r_N - g.lmo.r_N).normalized()) == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("Task 6: tracking errors at t = 0", "[published]") {
  const State x0 = capstone_initial_state();
  struct Case {
    Mode mode;
    Vec3 sigma, omega;
  };
  const Case cases[] = {
      {Mode::sun, {-0.775420766459, -0.473868246169, 0.0430789314699}, {0.0174532925199, 0.0305432619099, -0.0383972435439}},
      {Mode::nadir, {0.262265229608, 0.554704565768, 0.039424050983}, {0.0168488320134, 0.0309287885602, -0.0389157630026}},
      {Mode::gmo, {0.0169719805587, -0.382802752844, 0.207613099166}, {0.0172970887217, 0.0306574428901, -0.0384368699169}},
  };
  for (const Case& c : cases) {
    const TrackingError e = tracking_error(x0.head<3>(), x0.tail<3>(), capstone_geometry.reference(c.mode, capstone_geometry.at(0)));
    INFO(mode_name(c.mode));
    CHECK(max_abs_diff(e.sigma_BR, c.sigma) < 5e-12);
    // 12 digits of 0.03 rad/s: 1e-14; the GMO case inherits the published rate's 2e-13 (Task 5)
    CHECK(max_abs_diff(e.omega_BR_B, c.omega) < 3e-13);
  }
}

TEST_CASE("closed-form GMO rate agrees with a central difference of [RcN]", "[frames]") {
  // A central difference converges as h^2 to the true rate: measured 3e-11 rad/s at h = 1 s
  // and 3e-13 at h = 0.1 s (rounding, eps/h ~ 1e-15, is still negligible there). The closed
  // form must sit on that limit: the difference must fall 100x when h falls 10x.
  double worst1 = 0.0, worst01 = 0.0;
  for (double t = 0.0; t <= 6500.0; t += 50.0) {
    const Reference closed = gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::closed_form);
    const Reference central = gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::central, 0.1);
    worst01 = std::max(worst01, max_abs_diff(closed.omega_RN_N, central.omega_RN_N));
    worst1 = std::max(worst1, max_abs_diff(closed.omega_RN_N,
                                           gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::central, 1.0).omega_RN_N));
    REQUIRE(max_abs_diff(closed.dcm_RN, central.dcm_RN) == 0.0);
  }
  CHECK(worst1 < 1e-10);
  CHECK(worst01 < 1e-12);
  CHECK(worst1 / worst01 == Approx(100.0).epsilon(0.05));
  const double worst = worst01;
  // and the forward difference is only first order: visibly worse at the same h
  double worst_fwd = 0.0;
  for (double t = 0.0; t <= 6500.0; t += 50.0)
    worst_fwd = std::max(worst_fwd, max_abs_diff(gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t).omega_RN_N,
                                                 gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::forward, 1.0).omega_RN_N));
  CHECK(worst_fwd > 100.0 * worst);
}

TEST_CASE("nadir rate agrees with a central difference of [RnN]", "[frames]") {
  for (double t : {0.0, 330.0, 2000.0}) {
    const double h = 0.5;
    const Mat3 c = capstone_geometry.reference(Mode::nadir, capstone_geometry.at(t)).dcm_RN;
    const Mat3 dc = (capstone_geometry.reference(Mode::nadir, capstone_geometry.at(t + h)).dcm_RN - capstone_geometry.reference(Mode::nadir, capstone_geometry.at(t - h)).dcm_RN) / (2 * h);
    const Vec3 omega_N = c.transpose() * untilde(-dc * c.transpose());
    // truncation |omega|^3 h^2 / 6 ~ 3e-11 rad/s
    CHECK(max_abs_diff(omega_N, capstone_geometry.reference(Mode::nadir, capstone_geometry.at(t)).omega_RN_N) < 1e-10);
  }
}

TEST_CASE("the readings of a finite-difference [omega~] are the elements they name", "[frames]") {
  // [a~] = [[0, -a3, a2], [a3, 0, -a1], [-a2, a1, 0]]; W = [a~] + S with a symmetric S, as a
  // difference's truncation error leaves it (1-based W_ij below)
  const Vec3 a(0.3, -0.7, 1.1);
  Mat3 S;
  S << 0.01, 0.02, 0.03, 0.02, 0.05, 0.07, 0.03, 0.07, 0.11;
  const Mat3 W = tilde(a) + S;
  CHECK(read_tilde(W, TildeReading::antisymmetric).isApprox(a, 1e-15));  // S drops out
  CHECK(read_tilde(W, TildeReading::vee) == Vec3(W(2, 1), W(0, 2), W(1, 0)));     // W32, W13, W21
  CHECK(read_tilde(W, TildeReading::upper) == Vec3(-W(1, 2), W(0, 2), -W(0, 1)));  // -W23, W13, -W12
  CHECK(read_tilde(W, TildeReading::lower) == Vec3(W(2, 1), -W(2, 0), W(1, 0)));   // W32, -W31, W21
  // each reading is off by the symmetric part's elements it picks up
  CHECK((read_tilde(W, TildeReading::vee) - a).isApprox(Vec3(S(2, 1), S(0, 2), S(1, 0)), 1e-13));
  // and on an exactly skew matrix all four agree
  for (TildeReading r : {TildeReading::vee, TildeReading::upper, TildeReading::lower})
    CHECK(read_tilde(tilde(a), r) == a);
  for (TildeReading r :
       {TildeReading::antisymmetric, TildeReading::vee, TildeReading::upper, TildeReading::lower, TildeReading::inertial})
    CHECK(tilde_reading_from_name(tilde_reading_name(r)) == r);
  CHECK(read_tilde(W, TildeReading::inertial) == read_tilde(W, TildeReading::vee));  // W formed in N by the caller
}

// The difference left in N (issue 32.4): [omega~]_N = -[RN]^T d[RN]/dt, its elements W32, W13, W21
// taken as N components. The same rate as the antisymmetric R-frame reading for an exact
// derivative; for a forward difference both are first order in h, and apart by the symmetric part
// of the truncation error that the inertial reading's elements pick up.
TEST_CASE("the inertial reading takes the difference of [RcN] in N and its elements as N components", "[frames]") {
  for (double t : {3100.0, 3600.0}) {
    INFO(t);
    const double h = 1.0;
    auto dcm = [&](double tt) { return gmo_dcm_RN(capstone_geometry.lmo.position_N(tt), capstone_geometry.gmo.position_N(tt)); };
    const Mat3 c = dcm(t), cdot = (dcm(t + h) - c) / h;
    const Mat3 W_N = -c.transpose() * cdot;  // written out here from eq. 18
    const Vec3 by_hand(W_N(2, 1), W_N(0, 2), W_N(1, 0));
    const Reference r = gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::forward, h, false, TildeReading::inertial);
    CHECK(r.dcm_RN == c);
    CHECK(max_abs_diff(r.omega_RN_N, by_hand) < 1e-18);  // |omega| ~ 1e-3 rad/s: a few ulps
    // a different reading from the R-frame vee one mapped to N (the symmetric error mixes in)
    const Vec3 vee_R = gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::forward, h, false, TildeReading::vee).omega_RN_N;
    CHECK(max_abs_diff(r.omega_RN_N, vee_R) > 1e-12);
    // first order: h / 10 cuts its error from the closed form tenfold (to 10 %)
    const Vec3 exact = gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t).omega_RN_N;
    const double e1 = max_abs_diff(r.omega_RN_N, exact);
    const double e01 = max_abs_diff(
        gmo_reference(capstone_geometry.lmo, capstone_geometry.gmo, t, RateMethod::forward, h / 10, false, TildeReading::inertial).omega_RN_N, exact);
    CHECK(e1 / e01 == Approx(10.0).epsilon(0.1));
  }
}

TEST_CASE("the rate-frame slip maps the GMO frame's rate with [B Rc]: omega_BR = omega_BN - [BN][RcN]^T N_omega", "[frames]") {
  MissionGeometry slip = capstone_geometry;
  slip.gmo_rate_mapped_with_BR = true;
  const MissionGeometry::At at = capstone_geometry.at(3500.0);
  const Reference right = capstone_geometry.reference(Mode::gmo, at), wrong = slip.reference(Mode::gmo, at);
  const Mat3 dcm_BN = mrp_to_dcm(Vec3(0.1, 0.2, -0.3));
  const Vec3 omega_BN_B(0.01, -0.02, 0.005);
  const TrackingError e = tracking_error(Vec3(0.1, 0.2, -0.3), omega_BN_B, wrong);
  const Mat3 dcm_BR = dcm_BN * right.dcm_RN.transpose();
  CHECK(max_abs_diff(e.omega_BR_B, omega_BN_B - dcm_BR * right.omega_RN_N) < 1e-17);
  CHECK(wrong.dcm_RN == right.dcm_RN);
  // the nadir and sun frames are untouched
  CHECK(slip.reference(Mode::nadir, at).omega_RN_N == capstone_geometry.reference(Mode::nadir, at).omega_RN_N);
}
