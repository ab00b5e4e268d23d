// The batch engine: each lane's every sample is the scalar run's (simulate()) to the bit, at every
// lane count this machine runs, full batches and partial ones, and its step counts are the scalar
// integrator's.
#include <catch2/catch.hpp>

#include <cstring>

#include "helpers.hpp"
#include "marsatt/batch.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/sinks.hpp"

using namespace marsatt;
using marsatt::test::same_bits;

namespace {

struct Recorded {
  double t;
  Mode mode;
  State x;
  Vec3 sigma_BR;
};

class Lanes final : public batch::LaneSink {
 public:
  explicit Lanes(int n) : runs(static_cast<std::size_t>(n)) {}
  void sample(double t, Mode mode, const double* x, const double* sigma_BR, int width) override {
    for (std::size_t l = 0; l < runs.size(); ++l) {
      Recorded r{t, mode, State::Zero(), Vec3::Zero()};
      for (int i = 0; i < 6; ++i) r.x[i] = x[i * width + static_cast<int>(l)];
      for (int i = 0; i < 3; ++i) r.sigma_BR[i] = sigma_BR[i * width + static_cast<int>(l)];
      runs[l].push_back(r);
    }
  }
  std::vector<std::vector<Recorded>> runs;
};

// Case l of a batch: its own attitude, rate, inertia (misaligned unless diagonal) and gains.
SimulationConfig case_config(SimulationConfig cfg, int l, bool diagonal) {
  const double a = 0.37 * (l + 1);
  cfg.x0 << 0.9 * std::sin(a), 0.5 * std::cos(3 * a), -0.3 + 0.1 * l, 0.01 * std::cos(a), -0.02 + 0.003 * l,
      0.015 * std::sin(2 * a);
  Mat3 I = Vec3(10.0 + 0.4 * l, 5.0 + 0.3 * std::sin(a), 7.5 - 0.2 * l).asDiagonal();
  if (!diagonal) {
    const Mat3 C = mrp_to_dcm(Vec3(0.01 * l + 0.02, -0.015, 0.005 * l));
    I = C * I * C.transpose();
  }
  cfg.inertia_B = I;
  if (cfg.law == ControlLaw::pd) cfg.gains = PdGains{0.0055 * (1.0 + 0.02 * l), 0.166 * (1.0 - 0.01 * l)};
  return cfg;
}

IntegratorConfig erk(ErkMethod m, double dt) {
  IntegratorConfig ic;
  ic.kind = IntegratorKind::erk;
  ic.erk.method = m;
  ic.erk.dt_s = dt;
  return ic;
}

}  // namespace

TEST_CASE("each lane of a batch is simulate() of its case to the bit, at every sample and lane count", "[batch]") {
  SimulationConfig mission;
  mission.final_time_s = 2500.0;  // through the sun -> nadir switch at 1918 s
  SimulationConfig free = mission;
  free.law = ControlLaw::none;
  free.final_time_s = 300.0;
  IntegratorConfig rk4;
  rk4.rk4.dt_s = 0.5;
  REQUIRE(!batch::widths().empty());
  for (const auto& [cfg, ic] : {std::pair{mission, rk4}, std::pair{free, rk4}, std::pair{mission, erk(ErkMethod::dopri5, 1.0)},
                                std::pair{free, erk(ErkMethod::verner6, 1.0)}, std::pair{free, erk(ErkMethod::fehlberg8, 0.5)}}) {
    REQUIRE(batch::batchable(cfg, ic));
    const std::vector<batch::Instant> instants = batch::guidance(cfg);
    for (bool diagonal : {true, false}) {
      for (int width : batch::widths()) {
        for (int n : {width, 1, width - 1}) {  // full, one lane, all but one (the rest pad)
          if (n < 1) continue;
          INFO(ic.label() << (cfg.law == ControlLaw::none ? ", torque-free" : ", PD") << ", "
                          << (diagonal ? "diagonal" : "misaligned") << " inertia, " << n << " of " << width
                          << " lanes (" << batch::target_name(width) << ")");
          std::vector<batch::Case> cases;
          std::vector<SimulationConfig> cfgs;
          for (int l = 0; l < n; ++l) {
            cfgs.push_back(case_config(cfg, l, diagonal));
            const SimulationConfig& c = cfgs.back();
            const RigidBody body(c.inertia_B);
            REQUIRE(body.diagonal() == diagonal);
            batch::Case k;
            k.x0 = make_state(mrp_start_set(c.x0.head<3>(), c.x0.tail<3>()), c.x0.tail<3>());
            k.inertia = body.inertia();
            k.inertia_inv = body.inertia_inv();
            const PdGains g = c.resolved_gains();
            k.K = g.K;
            k.P = g.P;
            cases.push_back(k);
          }
          Lanes lanes(n);
          const batch::Outcome o = batch::run(cfg, ic, diagonal, cases.data(), n, instants, lanes, width);
          REQUIRE(o.finite);
          int differing = 0;
          for (int l = 0; l < n; ++l) {
            const RigidBody body(cfgs[static_cast<std::size_t>(l)].inertia_B);
            auto integ = make_integrator(ic, body);
            Recorder rec;
            const SimulationResult sim = simulate(cfgs[static_cast<std::size_t>(l)], *integ, &rec);
            const auto& mine = lanes.runs[static_cast<std::size_t>(l)];
            REQUIRE(mine.size() == rec.samples.size());
            for (std::size_t k = 0; k < mine.size(); ++k) {
              const Sample& s = rec.samples[k];
              differing += mine[k].t != s.t || mine[k].mode != s.mode;
              for (int i = 0; i < 6; ++i) differing += !same_bits(mine[k].x[i], s.x[i]);
              for (int i = 0; i < 3; ++i) differing += !same_bits(mine[k].sigma_BR[i], s.error.sigma_BR[i]);
            }
            CHECK(o.steps == sim.stats.steps);
            CHECK(o.rhs_evals == sim.stats.rhs_evals);
          }
          CHECK(differing == 0);
        }
      }
    }
  }
}

TEST_CASE("the batch engine takes sampled rk4 and erk only, and refuses a batch it cannot hold", "[batch]") {
  SimulationConfig cfg;
  IntegratorConfig ic;
  CHECK(batch::batchable(cfg, ic));
  ic.rk4.switch_in_stages = true;  // a slip: the stages' switch is not the scalar loop's
  CHECK_FALSE(batch::batchable(cfg, ic));
  ic = IntegratorConfig{};
  for (IntegratorKind k : {IntegratorKind::cvode, IntegratorKind::arkode, IntegratorKind::splitting}) {
    ic.kind = k;
    CHECK_FALSE(batch::batchable(cfg, ic));
  }
  ic = IntegratorConfig{};
  SimulationConfig c = cfg;
  c.timing = ControlTiming::continuous;
  CHECK_FALSE(batch::batchable(c, ic));
  c = cfg;
  c.segment_handoff_s = 1.0;
  CHECK_FALSE(batch::batchable(c, ic));
  c = cfg;
  c.sigma_BR_by_subtraction = true;
  CHECK_FALSE(batch::batchable(c, ic));
  c = cfg;
  c.final_time_s = 2e6;  // 2e6 control instants: the scalar engine streams them
  CHECK_FALSE(batch::batchable(c, ic));

  const std::vector<batch::Instant> instants = batch::guidance(cfg);
  CHECK(instants.size() == 6501);  // t = 0, 1, ..., 6500 s
  const int w = batch::widths().front();
  std::vector<batch::Case> cases(static_cast<std::size_t>(w) + 1);
  Lanes lanes(w + 1);
  CHECK_THROWS_AS(batch::run(cfg, ic, true, cases.data(), w + 1, instants, lanes), std::invalid_argument);
  CHECK_THROWS_AS(batch::run(cfg, ic, true, cases.data(), 1, instants, lanes, 3), std::invalid_argument);
}
