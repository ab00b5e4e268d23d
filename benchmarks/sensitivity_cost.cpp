// Cost of the exact sensitivities: all 14 derivatives of a mission in one dual-number pass (and
// through CVODES for cvode) against the plain run, and against 29 finite-difference runs (central
// differences of 14 inputs and the nominal), side by side in one process. Prints and saves
// docs/results/sensitivity_cost.{csv,md}.
#include <algorithm>
#include <vector>

#include "marsatt/sensitivity.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::study;

namespace {

// The median of `repeats` wall times of fn() (interleaved runs of each kind, so drift in the
// machine's speed falls on both).
template <class F>
double time_once(F&& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  return seconds_since(t0);
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv, "sensitivity_cost: the dual-number sensitivities against the plain run");
  SimulationConfig cfg;
  if (args.quick) cfg.final_time_s = 650.0;
  const int repeats = args.quick ? 3 : 31;
  using K = IntegratorKind;
  const std::vector<IntegratorConfig> ics = {make_config(K::rk4, "", 1.0), make_config(K::erk, "verner6", 1.0),
                                             make_config(K::erk, "dopri5", 1.0), make_config(K::splitting, "lp2", 1.0),
                                             make_config(K::splitting, "lp4", 1.0), make_config(K::cvode, "adams", 1e-10)};
  // The dual run on this machine's widest vectors, and on AVX2's on every machine (the cost where
  // there is no AVX-512); cvode's sensitivity right-hand side always takes AVX2's.
  std::string csv = "integrator,plain_run_s,sensitivity_s,ratio,sensitivity_avx2_s,ratio_avx2,finite_difference_ratio\n";
  std::string md = fmt::format(
      "Medians of {} interleaved runs of the {} s mission (7 for cvode), in one process ({}; the widest vectors "
      "here: {}).\n\n"
      "| integrator | plain run [ms] | all 14 derivatives [ms] | ratio | with AVX2's vectors [ms] | ratio | 29 finite-difference runs |\n"
      "|---|---|---|---|---|---|---|\n",
      repeats, cfg.final_time_s, machine(), sensitivity_vectors());
  for (const IntegratorConfig& ic : ics) {
    const RigidBody body(cfg.inertia_B);
    std::vector<double> plain, dual, avx2;
    const int n = ic.kind == K::cvode ? std::min(repeats, 7) : repeats;  // CVODES: about a second a pass
    for (int r = 0; r < n; ++r) {
      plain.push_back(time_once([&] {
        auto integ = make_integrator(ic, body);
        CheckpointRecorder rec;
        simulate(cfg, *integ, &rec);
      }));
      dual.push_back(time_once([&] { (void)sensitivity(cfg, ic); }));
      avx2.push_back(time_once([&] { (void)sensitivity(cfg, ic, false); }));
    }
    const double p = median(plain), d = median(dual), a = median(avx2);
    csv += fmt::format("{},{},{},{},{},{},{}\n", ic.label(), p, d, d / p, a, a / p, 29.0);
    md += fmt::format("| {} | {:.3f} | {:.3f} | {:.2f}x | {:.3f} | {:.2f}x | 29x |\n", ic.label(), 1e3 * p, 1e3 * d, d / p,
                      1e3 * a, a / p);
    std::printf("%-22s plain %.3f ms, all 14 derivatives %.3f ms: %.2fx (AVX2's vectors %.2fx)\n", ic.label().c_str(),
                1e3 * p, 1e3 * d, d / p, a / p);
  }
  write(args, "sensitivity_cost.csv", csv);
  write(args, "sensitivity_cost.md", md);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "sensitivity_cost: %s\n", e.what());
  return 1;
}
