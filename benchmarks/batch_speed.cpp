// The batch engine against the scalar engine, side by side in one run: 1000-case mission sweeps
// (rk4, and erk verner6) on one thread and on two, interleaved, the median of five each; the
// cost per trajectory-step beside the published anchors; and where a batch sweep's time goes
// (the cases' set-up, the guidance, the lanes, and the sink that takes the samples).
//   study_batch_speed [--out DIR] [--quick]
#include <algorithm>
#include <thread>

#include "marsatt/batch.hpp"
#include "marsatt/kinematics.hpp"
#include "marsatt/studies/sweep_runner.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::studies;

namespace {

std::string spec_text(const std::string& integrator, long long cases) {
  return fmt::format(R"([integrator]
{}
[sweep]
cases = {}
seed = 1
[sweep.dispersion]
sigma_BN0 = "uniform"
omega_BN_B0_sigma_deg_s = [0.5, 0.5, 0.5]
inertia_rel_sigma = 0.05
)",
                     integrator, cases);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct NullLanes final : batch::LaneSink {
  void sample(double, Mode, const double*, const double*, int) override {}
};

// A whole sweep of every case, its results dropped as they come (the engine's work alone).
double sweep_seconds(const SweepSpec& spec, const Engine& e, int threads, long long* steps = nullptr) {
  std::vector<long long> all(static_cast<std::size_t>(spec.total_cases()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<long long>(i);
  const auto t0 = std::chrono::steady_clock::now();
  run_cases_into(spec, std::nullopt, all, threads, [&](std::size_t, CaseResult&& r) {
    if (steps != nullptr) *steps = r.steps;
  }, {}, e);
  return study::seconds_since(t0);
}

}  // namespace

int main(int argc, char** argv) {
  const study::Args a = study::parse_args(argc, argv, "The batch engine's throughput against the scalar engine's");
  const long long n = a.quick ? 64 : 1000;
  const int reps = a.quick ? 1 : 5;
  const Engine scalar{Engine::Kind::scalar, 0}, batched{Engine::Kind::batch, 0};
  const int width = batch::widths().empty() ? 0 : batch::widths().front();
  std::string md = fmt::format("Machine: {}. Batch engine: {} lanes ({}). `build/benchmarks/study_batch_speed`, {} "
                               "cases per sweep, each figure the median of {} interleaved runs.\n\n",
                               study::machine(), width, batch::target_name(width), n, reps);
  md += "| sweep | scalar, 1 thread | batch, 1 thread | batch per core | scalar, 2 threads | batch, 2 threads | batch 2 threads / 1 | "
        "batch ns per trajectory-step (per core) |\n|---|---|---|---|---|---|---|---|\n";
  std::string csv = "sweep,cases,steps_per_case,scalar_1_s,batch_1_s,scalar_2_s,batch_2_s,batch_per_core_speedup,"
                    "batch_two_core_speedup,batch_ns_per_trajectory_step\n";
  for (const auto& [name, integrator] : {std::pair{"rk4 mission", "kind = \"rk4\""},
                                         std::pair{"erk verner6 mission", "kind = \"erk\"\nmethod = \"verner6\""}}) {
    const SweepSpec spec = parse_sweep(spec_text(integrator, n), name);
    long long steps = 0;
    std::vector<double> s1, b1, s2, b2;
    for (int r = 0; r < reps; ++r) {
      study::progress(fmt::format("{}: run {} of {}", name, r + 1, reps));
      s1.push_back(sweep_seconds(spec, scalar, 1, &steps));
      b1.push_back(sweep_seconds(spec, batched, 1));
      s2.push_back(sweep_seconds(spec, scalar, 2));
      b2.push_back(sweep_seconds(spec, batched, 2));
    }
    const double ms1 = median(s1), mb1 = median(b1), ms2 = median(s2), mb2 = median(b2);
    const double ns_step = mb1 * 1e9 / (static_cast<double>(n) * static_cast<double>(steps));
    md += fmt::format("| {} | {:.3f} s | {:.3f} s | **{:.2f}x** | {:.3f} s | {:.3f} s | **{:.2f}x** | {:.1f} ns |\n", name, ms1,
                      mb1, ms1 / mb1, ms2, mb2, mb1 / mb2, ns_step);
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", name, n, steps, ms1, mb1, ms2, mb2, ms1 / mb1, mb1 / mb2, ns_step);
  }

  // Where one thread's batch sweep of the rk4 mission goes: the same steps as the runner, timed apart.
  const SweepSpec spec = parse_sweep(spec_text("kind = \"rk4\"", n), "rk4 mission");
  std::vector<double> prep_s, guid_s, lanes_s, full_s;
  long long steps = 0;
  for (int r = 0; r < reps; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    std::vector<batch::Case> cases;
    SimulationConfig cfg;
    IntegratorConfig ic;
    bool diagonal = true;
    for (long long i = 0; i < n; ++i) {
      const Scenario s = dispersed_scenario(spec, i);
      cfg = s.simulation();
      ic = s.integrator_config();
      const RigidBody body(cfg.inertia_B);
      const PdGains g = cfg.resolved_gains();
      diagonal = body.diagonal();
      cases.push_back({make_state(mrp_start_set(cfg.x0.head<3>(), cfg.x0.tail<3>()), cfg.x0.tail<3>()), body.inertia(),
                       body.inertia_inv(), g.K, g.P});
    }
    prep_s.push_back(study::seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    const std::vector<batch::Instant> instants = batch::guidance(cfg);
    guid_s.push_back(study::seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    NullLanes none;
    for (long long b = 0; b < n; b += width)
      (void)batch::run(cfg, ic, diagonal, cases.data() + b, static_cast<int>(std::min<long long>(width, n - b)), instants,
                       none, width);
    lanes_s.push_back(study::seconds_since(t0));
    full_s.push_back(sweep_seconds(spec, batched, 1, &steps));
  }
  const double prep = median(prep_s), guid = median(guid_s), lanes = median(lanes_s), full = median(full_s);
  const double sink = std::max(0.0, full - prep - guid - lanes);
  const double trajectory_steps = static_cast<double>(n) * static_cast<double>(steps);
  md += fmt::format("\nWhere one thread's batch sweep of the rk4 mission goes ({:.3f} s, {:.1f} ns per trajectory-step):\n\n"
                    "| part | time | share | ns per trajectory-step |\n|---|---|---|---|\n",
                    full, full * 1e9 / trajectory_steps);
  for (const auto& [part, t] : {std::pair{"the cases' set-up (dispersed scenario, body, gains)", prep},
                                std::pair{"the guidance (orbits, frames, modes: once per run)", guid},
                                std::pair{"the lanes (tracking error, PD, RK4 stages, MRP switch)", lanes},
                                std::pair{"the sink (samples to metrics) and the pool", sink}})
    md += fmt::format("| {} | {:.4f} s | {:.1f} % | {:.2f} ns |\n", part, t, 100.0 * t / full, t * 1e9 / trajectory_steps);
  md += fmt::format("\nAnchors, per core: explicitly vectorised RK4 on a 3-state system 1.0 ns per trajectory-step "
                    "(Nagy et al.); DiffEqGPU's CPU ensemble 93 ns per trajectory-step per thread; heyoka's batch mode "
                    "3.1x its scalar mode. Here a trajectory-step is one 1 s RK4 step of the 6-state body with its "
                    "control: {:.1f} ns in the lanes, {:.1f} ns in all.\n",
                    lanes * 1e9 / trajectory_steps, full * 1e9 / trajectory_steps);
  const std::string parts = fmt::format(
      "cases,steps_per_case,full_s,setup_s,guidance_s,lanes_s,sink_s,lanes_ns_per_trajectory_step\n{},{},{},{},{},{},{},{}\n", n,
      steps, full, prep, guid, lanes, sink, lanes * 1e9 / trajectory_steps);
  std::fputs(md.c_str(), stdout);
  study::write(a, "batch_speed.md", md);
  study::write(a, "batch_speed.csv", csv);
  study::write(a, "batch_speed_parts.csv", parts);
  return 0;
}
