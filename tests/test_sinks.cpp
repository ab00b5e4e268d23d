// Streaming outputs: what simulate() hands its sink, and the sinks themselves.
#include <catch2/catch.hpp>

#include <filesystem>
#include <unistd.h>

#include "helpers.hpp"
#include "marsatt/integrators.hpp"
#include "marsatt/simulation.hpp"
#include "output.hpp"

using namespace marsatt;
using marsatt::test::max_abs_diff;

namespace {

// Counts what it is handed and checks that it came in time order.
struct Counting final : SampleSink {
  long long expected = -1, got = 0, finishes = 0;
  double last_t = -1.0;
  bool ordered = true;
  void begin(long long n) override { expected = n; }
  void record(const Sample& s) override {
    ordered = ordered && s.t > last_t;
    last_t = s.t;
    ++got;
  }
  void finish() override { ++finishes; }
};

SimulationConfig short_mission(double tf, double output_interval) {
  SimulationConfig cfg;
  cfg.final_time_s = tf;
  cfg.output_interval_s = output_interval;
  return cfg;
}

}  // namespace

TEST_CASE("simulate hands every recorded sample to the sink, once, in order, as announced", "[sinks]") {
  const RigidBody body(capstone_inertia());
  // The last sample is the final time even when the cadence does not reach it (3001 is not a
  // multiple of 10), so 301 + 1 samples; a cadence that divides gives n + 1.
  for (const auto& [tf, dt_out, n] : {std::tuple{3001.0, 10.0, 302LL}, std::tuple{600.0, 1.0, 601LL},
                                      std::tuple{600.0, 600.0, 2LL}}) {
    for (IntegratorKind kind : {IntegratorKind::rk4, IntegratorKind::cvode}) {
      IntegratorConfig ic;
      ic.kind = kind;
      auto integ = make_integrator(ic, body);
      Counting c;
      const SimulationResult r = simulate(short_mission(tf, dt_out), *integ, &c);
      CHECK(c.expected == n);
      CHECK(c.got == n);
      CHECK(r.samples_recorded == n);
      CHECK(c.finishes == 1);
      CHECK(c.ordered);
      CHECK(r.first.t == 0.0);
      CHECK(r.last.t == tf);
    }
  }
}

TEST_CASE("a run without a sink keeps the same first and last samples as a recorded one", "[sinks]") {
  const RigidBody body(capstone_inertia());
  Rk4Integrator a(body, Rk4Settings{}), b(body, Rk4Settings{});
  const SimulationConfig cfg = short_mission(900.0, 1.0);
  const SimulationResult bare = simulate(cfg, a);
  const Recording rec = simulate_recorded(cfg, b);
  REQUIRE(rec.samples.size() == 901);
  CHECK(bare.samples_recorded == 901);
  CHECK(max_abs_diff(bare.last.x, rec.samples.back().x) == 0.0);  // the same arithmetic, bit for bit
  CHECK(max_abs_diff(bare.first.x, rec.samples.front().x) == 0.0);
  CHECK(bare.last.T == rec.samples.back().T);
  CHECK(bare.stats.rhs_evals == rec.stats.rhs_evals);
}

TEST_CASE("the decimator passes every n-th sample and always the last", "[sinks]") {
  const RigidBody body(capstone_inertia());
  Rk4Integrator integ(body, Rk4Settings{});
  for (long long every : {1LL, 7LL, 100LL, 1000LL}) {
    Recorder rec;
    Decimator d(rec, every);
    const SimulationResult r = simulate(short_mission(650.0, 1.0), integ, &d);  // 651 samples
    std::vector<double> want;
    for (long long k = 0; k <= 650; k += every) want.push_back(static_cast<double>(k));
    if (want.back() != 650.0) want.push_back(650.0);
    REQUIRE(rec.samples.size() == want.size());
    for (std::size_t i = 0; i < want.size(); ++i) CHECK(rec.samples[i].t == want[i]);
    CHECK(max_abs_diff(rec.samples.back().x, r.last.x) == 0.0);
  }
  Recorder rec;
  CHECK_THROWS_AS(Decimator(rec, 0), std::invalid_argument);
}

TEST_CASE("an in-memory recorder refuses a run longer than its cap before it starts", "[sinks]") {
  const RigidBody body(capstone_inertia());
  Rk4Integrator integ(body, Rk4Settings{});
  Recorder small(100);
  CHECK_THROWS_WITH(simulate(short_mission(6500.0, 1.0), integ, &small),
                    Catch::Contains("the run records 6501 samples, more than the 100"));
  CHECK(small.samples.empty());
  CHECK(integ.stats().steps == 0);  // refused, not run
}

TEST_CASE("an uncommitted CSV leaves neither the file nor its temporary", "[sinks][csv]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("marsatt-sinks-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "h.csv").string();
  {
    app::CsvHistoryWriter w(path);
    const RigidBody body(capstone_inertia());
    Rk4Integrator integ(body, Rk4Settings{});
    (void)simulate(short_mission(100.0, 1.0), integ, &w);
    CHECK(w.rows() == 101);
    CHECK_FALSE(fs::exists(path));  // nothing finished-looking before commit
  }
  CHECK(fs::is_empty(dir));
  {
    app::CsvHistoryWriter w(path);
    w.commit();
  }
  CHECK(fs::exists(path));
  CHECK(fs::file_size(path) == app::history_csv_header().size());
  fs::remove_all(dir);
}
