// The batch engine's entry points: the guidance made once, and the dispatch to the kernel built
// for the widest instruction set this machine has (kernel.hpp, kernel_<target>.cpp).
#include "marsatt/batch.hpp"

#if MARSATT_BATCH_X86 || MARSATT_BATCH_NEON
#include <xsimd/xsimd.hpp>
#endif

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kernel_api.hpp"
#include "marsatt/mission.hpp"

namespace marsatt::batch {

namespace {

// simulate()'s control instants: a longer run than this is left to the scalar engine, which
// streams it, rather than hold its guidance (100 bytes an instant).
constexpr long long kMaxInstants = 1'000'000;

long long periods_of(const SimulationConfig& cfg) {
  return static_cast<long long>(std::ceil(cfg.final_time_s / cfg.control_period_s - 1e-9));
}

// A target runs when the compiler built its kernel, the processor has it (xsimd's cpuid), and
// the operating system saves its registers (GCC's __builtin_cpu_supports asks it; xsimd 8.1
// does not).
struct Target {
  int width;
  const char* name;
  bool available;
};

std::vector<Target> targets() {
  std::vector<Target> t;
#if MARSATT_BATCH_X86
  const auto has = xsimd::available_architectures();
  __builtin_cpu_init();
  t.push_back({8, "avx512f", has.avx512f && __builtin_cpu_supports("avx512f") != 0});
  t.push_back({4, "avx2", has.avx2 && __builtin_cpu_supports("avx2") != 0});
  t.push_back({2, "sse2", true});  // x86-64's baseline
#elif MARSATT_BATCH_NEON
  t.push_back({2, "neon64", true});  // AArch64's baseline
#endif
  return t;
}

}  // namespace

std::vector<Instant> guidance(const SimulationConfig& cfg) {
  const ModeSelector modes(cfg.rules);
  const double tc = cfg.control_period_s, tf = cfg.final_time_s;
  const long long n = periods_of(cfg);
  std::vector<Instant> out;
  out.reserve(static_cast<std::size_t>(n + 1));
  for (long long k = 0; k <= n; ++k) {
    Instant g;
    g.t = std::min(static_cast<double>(k) * tc, tf);
    const MissionGeometry::At geo = cfg.geometry.at(g.t);
    g.mode = cfg.fixed_mode ? *cfg.fixed_mode : modes.select(geo);
    g.ref = cfg.geometry.reference(g.mode, geo);
    out.push_back(g);
  }
  return out;
}

bool batchable(const SimulationConfig& cfg, const IntegratorConfig& ic) {
  if (widths().empty()) return false;
  if (cfg.timing != ControlTiming::sampled || cfg.segment_handoff_s != 0.0 || cfg.sigma_BR_by_subtraction ||
      cfg.reference_offset_s != 0.0)
    return false;
  if (!(cfg.control_period_s > 0.0) || !(cfg.final_time_s > 0.0) || periods_of(cfg) + 1 > kMaxInstants) return false;
  return (ic.kind == IntegratorKind::rk4 && !ic.rk4.switch_in_stages) || ic.kind == IntegratorKind::erk;
}

const std::vector<int>& widths() {
  static const std::vector<int> w = [] {
    std::vector<int> r;
    for (const Target& t : targets())
      if (t.available) r.push_back(t.width);
    return r;
  }();
  return w;
}

std::string target_name(int width) {
  for (const Target& t : targets())
    if (t.width == width) return t.name;
  return "none";
}

Outcome run(const SimulationConfig& cfg, const IntegratorConfig& ic, bool diagonal, const Case* cases, int n,
            const std::vector<Instant>& instants, LaneSink& sink, int width) {
  const std::vector<int>& w = widths();
  if (w.empty()) throw std::logic_error("batch: no SIMD target in this build");
  if (width == 0) width = w.front();
  if (std::find(w.begin(), w.end(), width) == w.end())
    throw std::invalid_argument("batch: this machine has no " + std::to_string(width) + "-lane target");
  if (n < 1 || n > width) throw std::invalid_argument("batch: a batch holds 1 to " + std::to_string(width) + " cases");
  const Job job{&cfg, &ic, diagonal, cases, n, instants.data(), static_cast<long long>(instants.size()), &sink};
#if MARSATT_BATCH_X86
  if (width == 8) return run_lanes<xsimd::avx512f>(job);
  if (width == 4) return run_lanes<xsimd::avx2>(job);
  return run_lanes<xsimd::sse2>(job);
#elif MARSATT_BATCH_NEON
  return run_lanes<xsimd::neon64>(job);
#else
  throw std::logic_error("batch: no SIMD target in this build");
#endif
}

}  // namespace marsatt::batch
