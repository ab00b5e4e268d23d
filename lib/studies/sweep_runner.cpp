// marsatt sweep, the runner: one case and its truth, the metrics taken as the run goes, the
// thread pool handing each result to a sink, the memory check, and the packing for MPI.
#include "marsatt/studies/sweep_runner.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

#include "marsatt/kinematics.hpp"
#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

namespace {

// Each sample's attitude of the truth run.
struct AttitudeRecorder final : SampleSink {
  std::vector<Vec3> sigma_BN;
  void begin(long long n) override { sigma_BN.reserve(static_cast<std::size_t>(n)); }
  void record(const Sample& s) override { sigma_BN.push_back(s.x.head<3>()); }
};

// The summary metrics of a run, as it goes: the pointing error where each mode interval ends and
// the largest attitude error against the truth.
struct CaseMetrics final : SampleSink {
  const std::vector<Vec3>* truth = nullptr;
  std::vector<double> ends;
  double max_err = 0.0;
  std::size_t k = 0;
  bool any = false;
  Mode mode = Mode::sun;
  double pe = 0.0;
  void record(const Sample& s) override {
    if (any && s.mode != mode) ends.push_back(pe);
    any = true;
    mode = s.mode;
    pe = s.pointing_error_deg;
    if (truth != nullptr) {
      if (k >= truth->size()) throw std::runtime_error("the truth run recorded fewer samples than the case");
      max_err = std::max(max_err, mrp_principal_angle(sub_mrp(s.x.head<3>(), (*truth)[k])));
    }
    ++k;
  }
  void finish() override {
    if (any) ends.push_back(pe);
  }
};

IntegratorConfig truth_config(Scenario s, const TruthSpec& t) {
  s.dt_s = t.dt_s.value_or(s.control_period_s / 8.0);
  s.rtol = t.rtol.value_or(1e-12);
  s.key_lines.erase("integrator.dt_s");
  s.key_lines.erase("integrator.rtol");
  return integrator_spec(s, t.integrator, "--truth");
}

}  // namespace

CaseResult run_case(const SweepSpec& spec, const std::optional<TruthSpec>& truth, long long index) {
  const Scenario s = dispersed_scenario(spec, index);
  const SimulationConfig cfg = s.simulation();
  const IntegratorConfig ic = s.integrator_config();
  CaseResult r;
  r.index = index;
  r.sigma_BN0 = s.sigma_BN0;
  r.omega_BN_B0_deg_s = s.omega_BN_B0_deg_s;
  r.inertia_kg_m2 = s.inertia_kg_m2;
  const PdGains g = cfg.resolved_gains();
  r.K = g.K;
  r.P = g.P;
  r.control_period_s = s.control_period_s;
  const RigidBody body(cfg.inertia_B);
  AttitudeRecorder reference;
  if (truth) {
    auto t = make_integrator(truth_config(s, *truth), body);
    (void)simulate(cfg, *t, &reference);
  }
  CaseMetrics m;
  m.truth = truth ? &reference.sigma_BN : nullptr;
  auto integ = make_integrator(ic, body);
  const SimulationResult res = simulate(cfg, *integ, &m);
  r.final_pointing_error_deg = res.last.pointing_error_deg;
  r.pointing_error_end_deg = std::move(m.ends);
  r.energy_rel_change = (res.last.T - res.first.T) / res.first.T;
  r.momentum_rel_change = (res.last.H_N.norm() - res.first.H_N.norm()) / res.first.H_N.norm();
  r.max_attitude_error_rad = truth ? m.max_err : std::nan("");
  r.rhs_evals = res.stats.rhs_evals;
  r.steps = res.stats.steps;
  return r;
}

double sweep_memory_bytes(const SweepSpec& spec) {
  // a row: the grid keys, 21 inputs and outputs, up to 8 interval ends (a mission has 5)
  const double numbers = static_cast<double>(spec.grid.size()) + 21.0 + 8.0;
  const double per_case = static_cast<double>(sizeof(CaseResult)) + 8.0 * (26.0 + 8.0) + 24.0 * numbers;
  return per_case * static_cast<double>(spec.total_cases());
}

void check_sweep_fits(const SweepSpec& spec, double memory_bytes) {
  if (memory_bytes <= 0.0)
    memory_bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  const double need = sweep_memory_bytes(spec);
  if (need > memory_bytes)
    throw InputError(fmt::format("{}: {} cases need about {:.3g} GB to hold and write their results, more than the "
                                 "{:.3g} GB of this machine: split the sweep (sweep.cases, sweep.seed, the grid) into "
                                 "several runs",
                                 spec.source, spec.total_cases(), need / 1e9, memory_bytes / 1e9));
}

void check_truth(const SweepSpec& spec, const TruthSpec& truth) {
  for (const Scenario& s : spec.points) {
    try {
      (void)truth_config(s, truth);
    } catch (const InputError& e) {
      throw InputError(std::string("--truth ") + truth.integrator + ": " + e.what());
    }
  }
}

std::vector<CaseResult> run_cases(const SweepSpec& spec, const std::optional<TruthSpec>& truth,
                                  const std::vector<long long>& indices, int threads,
                                  const std::function<void(long long)>& progress) {
  std::vector<CaseResult> out(indices.size());
  run_cases_into(spec, truth, indices, threads, [&](std::size_t k, CaseResult&& r) { out[k] = std::move(r); },
                 progress);
  return out;
}

void run_cases_into(const SweepSpec& spec, const std::optional<TruthSpec>& truth, const std::vector<long long>& indices,
                    int threads, const CaseSink& sink, const std::function<void(long long)>& progress) {
  std::mutex sink_mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<long long> done{0};
  std::atomic<bool> failed{false};
  std::mutex m;
  long long fail_index = std::numeric_limits<long long>::max();
  std::string fail_what;
  bool fail_input = false;
  std::condition_variable finished;
  int running = 0;
  auto work = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= indices.size() || failed) {
        const std::lock_guard<std::mutex> lock(m);
        if (--running == 0) finished.notify_all();
        return;
      }
      try {
        CaseResult r = run_case(spec, truth, indices[k]);
        const std::lock_guard<std::mutex> lock(sink_mutex);
        sink(k, std::move(r));
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(m);
        if (indices[k] < fail_index) {  // the lowest failing case is reported, whatever the timing
          fail_index = indices[k];
          fail_what = e.what();
          fail_input = dynamic_cast<const InputError*>(&e) != nullptr;
        }
        failed = true;
      }
      ++done;
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(indices.size(), 1))));
  // A thread that cannot start (a memory or process limit) stops the sweep: the ones that
  // started finish their case and are joined, and the error says so (a std::thread left
  // joinable by the exception would abort the process, and a Python interpreter with it).
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  std::string start_error;
  for (int i = 0; i < n; ++i) {
    {
      const std::lock_guard<std::mutex> lock(m);
      ++running;
    }
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {
      const std::lock_guard<std::mutex> lock(m);
      if (--running == 0) finished.notify_all();
      start_error = fmt::format("sweep: thread {} of {} could not start ({}): use fewer threads", i + 1, n, e.what());
      failed = true;
      break;
    }
  }
  {  // progress every 100 ms, and no waiting past the last case
    std::unique_lock<std::mutex> lock(m);
    while (!finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return running == 0; }))
      if (progress) {
        lock.unlock();
        progress(done);
        lock.lock();
      }
  }
  for (auto& t : pool) t.join();
  if (!start_error.empty()) throw CaseError(start_error, 0, true);
  if (failed) {
    throw CaseError(fmt::format("case {} (grid point {}, case {}): {}", fail_index, fail_index / spec.cases + 1,
                                fail_index % spec.cases, fail_what),
                    fail_index, fail_input);
  }
  if (progress) progress(done);
}

void pack(const CaseResult& r, std::vector<double>& out) {
  out.push_back(static_cast<double>(r.index));
  for (int i = 0; i < 3; ++i) out.push_back(r.sigma_BN0[i]);
  for (int i = 0; i < 3; ++i) out.push_back(r.omega_BN_B0_deg_s[i]);
  for (int i = 0; i < 9; ++i) out.push_back(r.inertia_kg_m2(i / 3, i % 3));
  for (double v : {r.K, r.P, r.control_period_s, r.final_pointing_error_deg, r.energy_rel_change,
                   r.momentum_rel_change, r.max_attitude_error_rad, static_cast<double>(r.rhs_evals),
                   static_cast<double>(r.steps), static_cast<double>(r.pointing_error_end_deg.size())})
    out.push_back(v);
  out.insert(out.end(), r.pointing_error_end_deg.begin(), r.pointing_error_end_deg.end());
}

CaseResult unpack(const double*& p) {
  CaseResult r;
  r.index = static_cast<long long>(*p++);
  for (int i = 0; i < 3; ++i) r.sigma_BN0[i] = *p++;
  for (int i = 0; i < 3; ++i) r.omega_BN_B0_deg_s[i] = *p++;
  for (int i = 0; i < 9; ++i) r.inertia_kg_m2(i / 3, i % 3) = *p++;
  r.K = *p++;
  r.P = *p++;
  r.control_period_s = *p++;
  r.final_pointing_error_deg = *p++;
  r.energy_rel_change = *p++;
  r.momentum_rel_change = *p++;
  r.max_attitude_error_rad = *p++;
  r.rhs_evals = static_cast<long long>(*p++);
  r.steps = static_cast<long long>(*p++);
  const auto n = static_cast<std::size_t>(*p++);
  r.pointing_error_end_deg.assign(p, p + n);
  p += n;
  return r;
}

}  // namespace marsatt::studies
