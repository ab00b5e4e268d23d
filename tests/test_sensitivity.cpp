// Exact discrete sensitivities: the loop at T = double is simulate() to the bit, the dual's values
// are double's, and every derivative agrees with Richardson-extrapolated central differences of
// simulate() runs whose inputs are perturbed here, by the definitions written out in this file.
#include <cstdlib>
#include <cstring>

#include "helpers.hpp"
#include "marsatt/dual.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/sensitivity.hpp"

using namespace marsatt;
using marsatt::test::same_bits;

namespace {

IntegratorConfig integrator(IntegratorKind kind, const std::string& method = "") {
  IntegratorConfig ic;
  ic.kind = kind;
  if (kind == IntegratorKind::erk) ic.erk.method = *erk_method_from_name(method);
  if (kind == IntegratorKind::splitting) ic.splitting.method = *splitting_method_from_name(method);
  return ic;
}

std::vector<IntegratorConfig> differentiable() {
  return {integrator(IntegratorKind::rk4),           integrator(IntegratorKind::erk, "dopri5"),
          integrator(IntegratorKind::erk, "verner6"), integrator(IntegratorKind::erk, "fehlberg8"),
          integrator(IntegratorKind::splitting, "lp2"), integrator(IntegratorKind::splitting, "lp4")};
}

std::vector<Checkpoint> simulated(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(ic, body);
  CheckpointRecorder rec;
  simulate(cfg, *integ, &rec);
  return rec.checkpoints;
}

// A body with principal axes away from the body axes (the full products, the eigen-frame).
SimulationConfig tilted_body() {
  SimulationConfig cfg;
  const Mat3 C = Eigen::AngleAxisd(0.3, Vec3(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  cfg.inertia_B = C * capstone_inertia() * C.transpose();
  cfg.inertia_B = (0.5 * (cfg.inertia_B + cfg.inertia_B.transpose())).eval();
  cfg.gains = PdGains{0.0055555555555555558, 0.16666666666666666};
  cfg.final_time_s = 1500.0;
  return cfg;
}

// The mission with the PD law inside the right-hand side (simulate()'s continuous control).
SimulationConfig continuous(SimulationConfig cfg) {
  cfg.timing = ControlTiming::continuous;
  return cfg;
}

// Continuous control from a fast spin: the tracking error passes 180 degrees inside the step from
// 10 to 11 s (the pointing error 179.98 degrees at 10 s, 177.6 at 11 s), where the law follows its
// quaternion branch until the step ends.
SimulationConfig spin_through_180() {
  SimulationConfig cfg = continuous(SimulationConfig{});
  cfg.fixed_mode = Mode::sun;
  cfg.final_time_s = 120.0;
  cfg.x0.tail<3>() = Vec3(0.0, 0.05, 0.3);
  return cfg;
}

// The run with the inputs p applied, by the definitions of sensitivity.hpp written out here.
SimulationConfig perturbed(const SimulationConfig& base, int input, double p) {
  SimulationConfig cfg = base;
  Eigen::Matrix<double, kSensitivityInputs, 1> d = Eigen::Matrix<double, kSensitivityInputs, 1>::Zero();
  d[input] = p;
  const auto turn = [](const Vec3& theta) {
    const double a = theta.norm();
    return a == 0.0 ? Mat3(Mat3::Identity()) : Mat3(Eigen::AngleAxisd(a, theta / a).toRotationMatrix());
  };
  const Vec3 sigma0 = mrp_start_set(base.x0.head<3>(), base.x0.tail<3>());
  if (input < 3) cfg.x0.head<3>() = dcm_to_mrp(turn(d.segment<3>(0)) * mrp_to_dcm(sigma0));
  cfg.x0.tail<3>() += d.segment<3>(3);
  const Mat3 I0 = base.inertia_B;
  if (input >= 6 && input < 9) {
    if (I0.isDiagonal(0.0)) {
      cfg.inertia_B = I0.diagonal().cwiseProduct(Vec3::Ones() + d.segment<3>(6)).asDiagonal();
    } else {  // inertia_rel_k: the moment whose principal axis has its largest component along b_k
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(I0);
      Vec3 f;
      for (int i = 0; i < 3; ++i) {
        int k = 0;
        eig.eigenvectors().col(i).cwiseAbs().maxCoeff(&k);
        f[i] = 1.0 + d[6 + k];
      }
      cfg.inertia_B = eig.eigenvectors() * eig.eigenvalues().cwiseProduct(f).asDiagonal() * eig.eigenvectors().transpose();
      cfg.inertia_B = (0.5 * (cfg.inertia_B + cfg.inertia_B.transpose())).eval();
    }
  }
  const Mat3 C = turn(d.segment<3>(9));
  cfg.inertia_B = (C * cfg.inertia_B * C.transpose()).eval();
  const PdGains g = base.resolved_gains();  // designed for the nominal inertia, then scaled
  cfg.gains = PdGains{g.K * (1.0 + d[12]), g.P * (1.0 + d[13])};
  return cfg;
}

// Central differences at h and h/2 and their Richardson extrapolation (error O(h^4)), with the
// extrapolation's own error estimated by |R - D(h/2)| (D's error is O(h^2), R's far below it).
struct Difference {
  std::vector<OutputVector> richardson, error;
};
Difference central_difference(const SimulationConfig& base, const IntegratorConfig& ic, int input, double h) {
  auto at = [&](double p) { return simulated(perturbed(base, input, p), ic); };
  const auto p1 = at(h), m1 = at(-h), p2 = at(0.5 * h), m2 = at(-0.5 * h);
  Difference d;
  for (std::size_t c = 0; c < p1.size(); ++c) {
    const OutputVector D1 = (p1[c].value - m1[c].value) / (2.0 * h);
    const OutputVector D2 = (p2[c].value - m2[c].value) / h;
    d.richardson.push_back((4.0 * D2 - D1) / 3.0);
    d.error.push_back((d.richardson.back() - D2).cwiseAbs());
  }
  return d;
}

// Each input's difference step: about 1e-4 of its scale (angles in rad, rates in rad/s, relative).
double step_of(int input) { return input >= 3 && input < 6 ? 1e-6 : 1e-4; }

}  // namespace

// The dual's values are double's to the bit: each of its operations computes the value as double
// does, and Eigen sums every number type in one order (EIGEN_DONT_VECTORIZE and
// EIGEN_UNROLLING_LIMIT=0, lib/CMakeLists.txt; before, Eigen summed double by SSE2 packets and a
// custom type by its unroller, and the two agreed to 1e-13 only).
TEST_CASE("the double loop is simulate() to the bit at every checkpoint, and the dual's values are its values",
          "[sensitivity]") {
  for (const SimulationConfig& cfg : {SimulationConfig{}, tilted_body(), continuous(SimulationConfig{}),
                                      continuous(tilted_body()), spin_through_180()}) {
    for (const IntegratorConfig& ic : differentiable()) {
      if (cfg.timing == ControlTiming::continuous && ic.kind == IntegratorKind::splitting) continue;
      INFO(ic.label() << (cfg.timing == ControlTiming::continuous ? ", continuous control" : ""));
      const std::vector<Checkpoint> loop = checkpoint_values(cfg, ic), sim = simulated(cfg, ic);
      const SensitivityResult dual = sensitivity(cfg, ic);
      REQUIRE(loop.size() == sim.size());
      REQUIRE(dual.checkpoints.size() == sim.size());
      if (cfg.final_time_s == 6500.0) CHECK(sim.size() == 5);  // the mission's five intervals (capstone.md)
      for (std::size_t c = 0; c < sim.size(); ++c) {
        CHECK(loop[c].t == sim[c].t);
        CHECK(loop[c].mode == sim[c].mode);
        for (int i = 0; i < kSensitivityOutputs; ++i) {
          CHECK(same_bits(loop[c].value[i], sim[c].value[i]));
          CHECK(same_bits(dual.checkpoints[c].value[i], sim[c].value[i]));
        }
      }
    }
  }
}

TEST_CASE("the dual in AVX-512's chunks of 8 gives the bits of AVX2's chunks of 4", "[sensitivity]") {
  // Each derivative lane is the same operations in the same order whatever the chunk, and nothing
  // is contracted into FMAs (-ffp-contract=off): the two runs must agree to the bit. On a machine
  // without AVX-512 both calls take the chunks of 4 and the check holds trivially.
  for (const SimulationConfig& cfg : {SimulationConfig{}, tilted_body()}) {
    for (const IntegratorConfig& ic : differentiable()) {
      INFO(ic.label());
      const SensitivityResult wide = sensitivity(cfg, ic), avx2 = sensitivity(cfg, ic, false);
      REQUIRE(wide.checkpoints.size() == avx2.checkpoints.size());
      int differing = 0;
      for (std::size_t c = 0; c < wide.checkpoints.size(); ++c)
        for (int i = 0; i < kSensitivityOutputs; ++i) {
          differing += !same_bits(wide.checkpoints[c].value[i], avx2.checkpoints[c].value[i]);
          for (int j = 0; j < kSensitivityInputs; ++j)
            differing += !same_bits(wide.checkpoints[c].jacobian(i, j), avx2.checkpoints[c].jacobian(i, j));
        }
      CHECK(differing == 0);
    }
  }
}

TEST_CASE("every derivative equals Richardson-extrapolated central differences of simulate()", "[sensitivity]") {
  SimulationConfig mission;
  // Under the sanitizers (MARSATT_SANITIZED, 30 times slower) the mission runs its first 2500 s:
  // every input and integrator, the sun interval and the sun -> nadir switch at 1918 s with it.
  if (std::getenv("MARSATT_SANITIZED") != nullptr) mission.final_time_s = 2500.0;
  for (const SimulationConfig& cfg : {mission, tilted_body(), continuous(mission), continuous(tilted_body())}) {
    for (const IntegratorConfig& ic : {integrator(IntegratorKind::rk4), integrator(IntegratorKind::erk, "verner6"),
                                       integrator(IntegratorKind::splitting, "lp2")}) {
      if (cfg.timing == ControlTiming::continuous && ic.kind == IntegratorKind::splitting) continue;
      INFO((cfg.timing == ControlTiming::continuous ? "continuous control" : "sampled control"));
      const SensitivityResult s = sensitivity(cfg, ic);
      for (int j = 0; j < kSensitivityInputs; ++j) {
        const Difference fd = central_difference(cfg, ic, j, step_of(j));
        for (std::size_t c = 0; c < s.checkpoints.size(); ++c) {
          for (int i = 0; i < kSensitivityOutputs; ++i) {
            const double exact = s.checkpoints[c].jacobian(i, j), r = fd.richardson[c][i];
            // the extrapolation's error, and rounding: ~1e-13 of the output over the step
            const double tol = 4.0 * fd.error[c][i] + 1e-12 * (1.0 + std::abs(s.checkpoints[c].value[i])) / step_of(j);
            if (!(std::abs(exact - r) <= tol))
              FAIL_CHECK(ic.label() << " t=" << s.checkpoints[c].t << " d " << sensitivity_outputs()[i].name << " / d "
                                    << sensitivity_inputs()[j].name << ": exact " << exact << ", differences " << r
                                    << " +- " << tol);
          }
        }
      }
    }
  }
}

// Review R4-01: a start on the unit sphere |sigma_BN0| = 1 (a half turn), where the run starts
// from mrp_start_set's choice of the two sets and a DCM -> MRP map returns Shepperd's, which can
// be the other one: the derivatives must be those of the set the run starts from. The differences
// turn [BN0] by R(theta) and start from Shepperd's set of the result: for a start that moves inward
// (mrp_start_set's rule) that run switches to the nominal's set within its first step, so every
// output after it is in the nominal's set.
TEST_CASE("the initial-attitude derivatives on the unit sphere are those of the set the run starts from",
          "[sensitivity]") {
  SimulationConfig base;
  base.fixed_mode = Mode::sun;
  base.final_time_s = 600.0;
  struct Start {
    Vec3 sigma, omega_deg_s;
  };
  const Vec3 sigma_RsN = dcm_to_mrp(test::published::RsN());
  REQUIRE(sigma_RsN.squaredNorm() == 1.0);  // the sun frame's own sigma_R/N lies on the sphere in double
  for (const Start& st : {Start{Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.0, 1.0)}, Start{Vec3(0.6, 0.0, 0.8), Vec3(1.0, 0.0, 1.0)},
                          Start{sigma_RsN, Vec3(0.2, 0.5, 0.3)}}) {
    SimulationConfig cfg = base;
    cfg.x0 = make_state(st.sigma, st.omega_deg_s * (M_PI / 180.0));
    REQUIRE(cfg.x0.head<3>().squaredNorm() == 1.0);
    // 4e-12 rad inside the sphere: no choice of set, the same derivatives to the differences' noise
    SimulationConfig inside = cfg;
    inside.x0.head<3>() *= 1.0 - 1e-12;
    for (const IntegratorConfig& ic : {integrator(IntegratorKind::rk4), integrator(IntegratorKind::erk, "dopri5"),
                                       integrator(IntegratorKind::splitting, "lp2")}) {
      INFO(ic.label() << ", sigma_BN0 = " << st.sigma.transpose());
      const Checkpoint on = sensitivity(cfg, ic).checkpoints.back(), in = sensitivity(inside, ic).checkpoints.back();
      for (int j = 0; j < 3; ++j) {
        const Difference fd = central_difference(cfg, ic, j, step_of(j));
        const double scale = fd.richardson.back().cwiseAbs().maxCoeff();
        REQUIRE(scale > 1e-4);  // a column that can tell a sign
        for (int i = 0; i < kSensitivityOutputs; ++i) {
          INFO("d " << sensitivity_outputs()[i].name << " / d " << sensitivity_inputs()[j].name << ": on the sphere "
                    << on.jacobian(i, j) << ", inside " << in.jacobian(i, j) << ", differences " << fd.richardson.back()[i]);
          // the extrapolation's error and rounding (as above), and the set: a turn about sigma's
          // own axis starts the runs at +h and -h on either side of the sphere, so their first steps
          // are taken in different sets, and a step's rounding and truncation depend on the set
          // (~5e-12 rad, docs/validate.md), which the differences divide by h. A derivative in the
          // wrong set is wrong by up to twice its column (0.2 here), far beyond either term.
          CHECK(std::abs(on.jacobian(i, j) - fd.richardson.back()[i]) <=
                4.0 * fd.error.back()[i] + (1e-12 * (1.0 + std::abs(on.value[i])) + 2e-11) / step_of(j));
          // 4e-12 rad inside the sphere: the same derivatives to 1e-6 of the column
          CHECK(std::abs(on.jacobian(i, j) - in.jacobian(i, j)) <= 1e-6 * scale);
        }
      }
    }
    // CVODES seeds from the same parameters: its derivatives at rtol 1e-12 are rk4's at dt = 1 s to
    // the truncation of rk4 (1e-3 of the column, measured 2e-5), and so of the same sign
    IntegratorConfig cv = integrator(IntegratorKind::cvode);
    cv.cvode.rtol = 1e-12;
    const Checkpoint c = sensitivity(cfg, cv).checkpoints.back(), r = sensitivity(cfg, integrator(IntegratorKind::rk4)).checkpoints.back();
    for (int j = 0; j < 3; ++j) {
      const double scale = r.jacobian.col(j).cwiseAbs().maxCoeff();
      INFO("cvode, sigma_BN0 = " << st.sigma.transpose() << ", column " << j << ": " << c.jacobian.col(j).transpose()
                                 << " against rk4's " << r.jacobian.col(j).transpose());
      CHECK((c.jacobian.col(j) - r.jacobian.col(j)).cwiseAbs().maxCoeff() <= 1e-3 * scale);
    }
  }
}

TEST_CASE("sensitivities refuse what they cannot differentiate, naming it", "[sensitivity]") {
  SimulationConfig cfg;
  CHECK_THROWS_WITH(sensitivity(cfg, integrator(IntegratorKind::arkode)), Catch::Contains("arkode is not one of them"));
  CHECK_THROWS_WITH(sensitivity(cfg, integrator(IntegratorKind::splitting, "exact")), Catch::Contains("lp2 or lp4"));
  cfg.timing = ControlTiming::continuous;
  CHECK_THROWS_WITH(sensitivity(cfg, integrator(IntegratorKind::splitting, "lp2")),
                    Catch::Contains("sensitivities through splitting take sampled control"));
  // the mission's tracking error passes 180 degrees at 4379 s under continuous control
  CHECK_THROWS_WITH(sensitivity(cfg, integrator(IntegratorKind::cvode)), Catch::Contains("passes 180 degrees at t = 4379"));
  cfg = SimulationConfig{};
  cfg.sigma_BR_by_subtraction = true;
  CHECK_THROWS_WITH(sensitivity(cfg, integrator(IntegratorKind::rk4)), Catch::Contains("slips"));
}

namespace {
// e^{At} of one axis of the linearised loop about a fixed reference, x = (s, omega):
// s' = omega / 4, I omega' = -K s - P omega, written out by hand: with the eigenvalues
// alpha +- i beta, e^{At} = e^{alpha t} [cos(beta t) 1 + sin(beta t) / beta (A - alpha 1)], and
// e^{alpha t} [1 + t (A - alpha 1)] at critical damping (beta = 0).
Eigen::Matrix2d oscillator_flow(double K, double P, double I, double t) {
  Eigen::Matrix2d A;
  A << 0.0, 0.25, -K / I, -P / I;
  const double alpha = -P / (2.0 * I), beta2 = K / (4.0 * I) - alpha * alpha;
  const Eigen::Matrix2d B = A - alpha * Eigen::Matrix2d::Identity();
  if (std::abs(beta2) < 1e-12 * K / I) return std::exp(alpha * t) * (Eigen::Matrix2d::Identity() + t * B);
  const double beta = std::sqrt(beta2);
  return std::exp(alpha * t) * (std::cos(beta * t) * Eigen::Matrix2d::Identity() + std::sin(beta * t) / beta * B);
}
}  // namespace

TEST_CASE("about a fixed reference, the sensitivity to the initial state is e^{At} of the linearised loop",
          "[sensitivity][physics]") {
  // Sun pointing (an inertial frame), a tiny error so that the loop is linear to O(1e-12), and
  // the gains of the capstone: axes with zeta = 0.71, 1 (critical), 0.82.
  const double K = 1.0 / 180.0, P = 1.0 / 6.0, t_end = 120.0;
  std::vector<double> worst;
  for (double tc : {0.04, 0.02}) {
    SimulationConfig cfg;
    cfg.fixed_mode = Mode::sun;
    cfg.gains = PdGains{K, P};
    cfg.final_time_s = t_end;
    cfg.control_period_s = cfg.output_interval_s = tc;
    cfg.x0 = make_state(dcm_to_mrp(mrp_to_dcm(Vec3(1e-6, -2e-6, 1.5e-6)) * test::published::RsN()), Vec3::Zero());
    IntegratorConfig ic = integrator(IntegratorKind::rk4);
    ic.rk4.dt_s = tc;
    const Checkpoint end = sensitivity(cfg, ic).checkpoints.back();
    REQUIRE(end.t == t_end);
    double w = 0.0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Matrix2d F = oscillator_flow(K, P, capstone_inertia()(i, i), t_end);
      // rows sigma_BR_i (6 + i) and omega_BR_B_i (9 + i); columns theta_i and omega_i. [BN0] ->
      // R(theta) [BN0] with R = I + [theta x] to first order, which as a DCM turns B by -theta:
      // sigma_BR = -theta / 4 to first order.
      Eigen::Matrix2d S;
      S << -4.0 * end.jacobian(6 + i, i), end.jacobian(6 + i, 3 + i), -4.0 * end.jacobian(9 + i, i),
          end.jacobian(9 + i, 3 + i);
      w = std::max(w, (S - F).cwiseAbs().maxCoeff() / F.cwiseAbs().maxCoeff());
      // no coupling between the axes in the linear loop: what there is comes from the 1e-6 offset
      // (sigma x theta / 2 terms), 1e-6 of the direct term's 0.5 at most
      CHECK(std::abs(end.jacobian(6 + (i + 1) % 3, i)) < 1e-6);
    }
    worst.push_back(w);
  }
  INFO("relative differences from e^{At}: " << worst[0] << " (tc = 0.04 s), " << worst[1] << " (tc = 0.02 s)");
  // the zero-order hold is first order in the control period: the difference halves with it
  CHECK(worst[1] < 1e-3);  // measured 3.9e-4
  CHECK(worst[0] / worst[1] > 1.8);
  CHECK(worst[0] / worst[1] < 2.2);
}

TEST_CASE("torque-free: the sensitivities are the derivatives of the exact Euler-Poinsot solution",
          "[sensitivity][physics]") {
  // Central differences with Richardson extrapolation of the closed form (no integrator), at the
  // end of a 300 s tumble; rk4 at dt = 0.05 s is that solution to ~1e-10, and so its derivatives.
  SimulationConfig cfg;
  cfg.law = ControlLaw::none;
  cfg.fixed_mode = Mode::sun;
  cfg.final_time_s = 300.0;
  cfg.control_period_s = cfg.output_interval_s = 1.0;
  IntegratorConfig ic = integrator(IntegratorKind::rk4);
  ic.rk4.dt_s = 0.05;
  const Checkpoint end = sensitivity(cfg, ic).checkpoints.back();
  const Vec3 sigma0 = cfg.x0.head<3>();
  auto exact = [&](int input, double p) {
    State x0 = cfg.x0;
    Mat3 I = cfg.inertia_B;
    if (input < 3) x0.head<3>() = dcm_to_mrp(Eigen::AngleAxisd(p, Vec3::Unit(input)).toRotationMatrix() * mrp_to_dcm(sigma0));
    else if (input < 6) x0[input] += p;
    else I(input - 6, input - 6) *= 1.0 + p;
    return EulerPoinsot(I, x0).state(cfg.final_time_s);
  };
  for (int j = 0; j < 9; ++j) {
    const double h = j >= 3 && j < 6 ? 1e-6 : 1e-4;
    const State d1 = (exact(j, h) - exact(j, -h)) / (2 * h), d2 = (exact(j, h / 2) - exact(j, -h / 2)) / h;
    const State r = (4 * d2 - d1) / 3;
    for (int i = 0; i < 6; ++i) {
      INFO("d " << sensitivity_outputs()[i].name << " / d " << sensitivity_inputs()[j].name);
      CHECK(std::abs(end.jacobian(i, j) - r[i]) <= 1e-6 * (1.0 + std::abs(r[i])) + 4 * std::abs(r[i] - d2[i]));
    }
  }
}

TEST_CASE("CVODES' forward sensitivities converge to the dual number's as the tolerance falls", "[sensitivity][cvodes]") {
  // The mission (8 MRP switches, each a located root with its jump): cvode's sensitivities at
  // rtol 1e-10 and 1e-12 against rk4's at dt = 0.05 s, whose own truncation (measured: the same
  // difference at dt = 0.2, 0.1 and 0.05 s) is far below. The error is taken per input, relative
  // to that input's largest derivative over the outputs at the checkpoint.
  SimulationConfig cfg;
  IntegratorConfig rk = integrator(IntegratorKind::rk4);
  rk.rk4.dt_s = 0.05;
  const SensitivityResult ref = sensitivity(cfg, rk);
  auto worst_at = [&](double rtol) {
    IntegratorConfig cv = integrator(IntegratorKind::cvode);
    cv.cvode.rtol = rtol;
    const SensitivityResult s = sensitivity(cfg, cv);
    REQUIRE(s.checkpoints.size() == ref.checkpoints.size());
    for (std::size_t c = 0; c < s.checkpoints.size(); ++c)  // the same run: cvode's values are rk4's to ~1e-9
      CHECK((s.checkpoints[c].value - ref.checkpoints[c].value).cwiseAbs().maxCoeff() < 1e-7);
    double worst = 0.0;
    for (std::size_t c = 0; c < s.checkpoints.size(); ++c)
      for (int j = 0; j < kSensitivityInputs; ++j) {
        const double scale = ref.checkpoints[c].jacobian.col(j).cwiseAbs().maxCoeff();
        if (scale > 0.0)
          worst = std::max(worst, (s.checkpoints[c].jacobian.col(j) - ref.checkpoints[c].jacobian.col(j)).cwiseAbs().maxCoeff() / scale);
      }
    return worst;
  };
  const double loose = worst_at(1e-10), tight = worst_at(1e-12);
  INFO("cvode against rk4 dt = 0.05 s: " << loose << " at rtol 1e-10, " << tight << " at rtol 1e-12");
  CHECK(tight < 1e-4);          // measured 3.1e-5
  CHECK(loose > 10.0 * tight);  // measured 60x: the tolerance, not a modelling difference
}

TEST_CASE("CVODES' forward sensitivities on continuous control: the dual rk4's in one mode, cvode's own differences across modes",
          "[sensitivity][cvodes]") {
  // The PD law inside the right-hand side: CVODES' sensitivity right-hand side is the dual law's.
  // In one mode (nadir, 1500 s) the dual rk4 at dt = 0.02 s is exact to its truncation, far
  // below the difference checked (measured 5e-9 per input, relative to its largest derivative).
  SimulationConfig one_mode = continuous(SimulationConfig{});
  one_mode.fixed_mode = Mode::nadir;
  one_mode.final_time_s = 1500.0;
  IntegratorConfig cv = integrator(IntegratorKind::cvode);
  cv.cvode.rtol = 1e-11;
  IntegratorConfig rk = integrator(IntegratorKind::rk4);
  rk.rk4.dt_s = 0.02;
  const SensitivityResult c = sensitivity(one_mode, cv), r = sensitivity(one_mode, rk);
  REQUIRE(c.checkpoints.size() == 1);
  for (int j = 0; j < kSensitivityInputs; ++j) {
    const double scale = r.checkpoints[0].jacobian.col(j).cwiseAbs().maxCoeff();
    INFO(sensitivity_inputs()[j].name);
    CHECK((c.checkpoints[0].jacobian.col(j) - r.checkpoints[0].jacobian.col(j)).cwiseAbs().maxCoeff() <= 1e-6 * scale);
  }
  // Across the mission's mode changes (two in 3100 s: located roots whose times depend on t
  // alone, which the sensitivities pass unchanged) and its MRP switches, against Richardson
  // differences of cvode's own runs (simulate(), rtol 1e-12), held to the same bound as the rk4
  // differences above. rk4 would not do here: it changes mode at a step end, up to dt late, so
  // its derivatives differ from the continuous ones by an amount that does not fall steadily with dt.
  SimulationConfig mission = continuous(SimulationConfig{});
  mission.final_time_s = 3100.0;
  IntegratorConfig tight = cv;
  tight.cvode.rtol = 1e-12;
  const SensitivityResult s = sensitivity(mission, tight);
  REQUIRE(s.checkpoints.size() == 3);  // sun, nadir, gmo
  for (int j : {3, 6, 12}) {  // omega_BN_B0_1, inertia_rel_1, K_rel
    const Difference fd = central_difference(mission, tight, j, step_of(j));
    REQUIRE(fd.richardson.size() == s.checkpoints.size());
    for (std::size_t k = 0; k < s.checkpoints.size(); ++k)
      for (int i = 0; i < kSensitivityOutputs; ++i) {
        const double exact = s.checkpoints[k].jacobian(i, j), d = fd.richardson[k][i];
        // the extrapolation's error, and rounding (as the rk4 test: 1e-12 of the output over the step)
        const double tol = 4.0 * fd.error[k][i] + 1e-12 * (1.0 + std::abs(s.checkpoints[k].value[i])) / step_of(j);
        if (!(std::abs(exact - d) <= tol))
          FAIL_CHECK("t=" << s.checkpoints[k].t << " d " << sensitivity_outputs()[i].name << " / d "
                          << sensitivity_inputs()[j].name << ": CVODES " << exact << ", differences " << d << " +- " << tol);
      }
  }
}
