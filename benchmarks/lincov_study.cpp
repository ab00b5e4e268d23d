// LinCov against the Monte Carlo: a spec's normal dispersions at x1, x3, x10 and x30 of a small
// baseline (1 deg attitude, 0.05 deg/s rates, 1 % inertia, 0.1 deg misalignment, 1 % gains), the
// ratio of the two 3 sigma per output and checkpoint, each output's integration error (rk4 dt = 1
// s against erk fehlberg8 dt = 1/8 s, the same sampled control), and the error budget at x1.
// Writes docs/results/lincov.{csv,md}, lincov_ratio.png and lincov_budget.png.
#include <cmath>
#include <map>
#include <thread>

#include "marsatt/studies/lincov.hpp"
#include "marsatt/studies/scenario.hpp"
#include "study.hpp"

using namespace marsatt;
using namespace marsatt::studies;
using namespace marsatt::study;

namespace {

std::string spec_text(double scale, long long cases, double final_time_s) {
  return fmt::format(R"([simulation]
final_time_s = {}
[sweep]
cases = {}
seed = 1
[sweep.dispersion]
sigma_BN0_sigma_deg = {}
omega_BN_B0_sigma_deg_s = [{}, {}, {}]
inertia_rel_sigma = {}
inertia_misalignment_sigma_deg = {}
gains_rel_sigma = {}
)",
                     final_time_s, cases, 1.0 * scale, 0.05 * scale, 0.05 * scale, 0.05 * scale, 0.01 * scale,
                     0.1 * scale, 0.01 * scale);
}

// The outputs of the scenario's run with another integrator, at the same checkpoints.
std::vector<Checkpoint> outputs_with(const Scenario& s, const IntegratorConfig& ic) {
  const SimulationConfig cfg = s.simulation();
  const RigidBody body(cfg.inertia_B);
  auto integ = make_integrator(ic, body);
  CheckpointRecorder rec;
  simulate(cfg, *integ, &rec);
  return rec.checkpoints;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse_args(argc, argv, "lincov_study: LinCov against a 1000-case Monte Carlo at four dispersion scales");
  const long long cases = args.quick ? 40 : 1000;
  const double tf = args.quick ? 2000.0 : 6500.0;
  // x1 to x30 as asked, and x0.1, x0.3 below them: where the ratio goes to 1, a difference at x1
  // is the response's curvature, not a wrong derivative
  const std::vector<double> scales = {0.1, 0.3, 1.0, 3.0, 10.0, 30.0};
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Checks checks;

  // The integration error of each output at each checkpoint: rk4 dt = 1 s (the spec's integrator)
  // against erk fehlberg8 at dt = 1/8 s.
  const SweepSpec base = parse_sweep(spec_text(1.0, cases, tf), "baseline");
  const Scenario& s0 = base.points.front();
  IntegratorConfig truth;
  truth.kind = IntegratorKind::erk;
  truth.erk.method = ErkMethod::fehlberg8;
  truth.erk.dt_s = 0.125;
  const std::vector<Checkpoint> mine = outputs_with(s0, s0.integrator_config()), ref = outputs_with(s0, truth);

  std::string csv = "scale,t,mode,output,nominal,integration_error,lincov_sigma,mc_mean,mc_sigma,ratio_3sigma,mc_mean_offset_sigmas,resolved,linear\n";
  std::string md, md_notes;
  std::string budget_csv = "t,output";
  for (const SensitivityName& n : sensitivity_inputs()) budget_csv += fmt::format(",{}", n.name);
  budget_csv += "\n";
  double lincov_s = 0.0, mc_s = 0.0;
  int within = 0, resolved_count = 0;
  std::map<std::pair<std::size_t, int>, double> ratio_small;  // (checkpoint, output) -> the x0.1 ratio
  std::vector<std::string> outside;
  for (double scale : scales) {
    const SweepSpec spec = parse_sweep(spec_text(scale, cases, tf), fmt::format("x{}", scale));
    const auto t0 = std::chrono::steady_clock::now();
    const LinCov l = lincov(spec, 0);
    const auto t1 = std::chrono::steady_clock::now();
    long long skipped = 0;
    const std::vector<MonteCarloCheckpoint> mc = monte_carlo(spec, 0, threads, &skipped);
    if (skipped > 0)
      md_notes += fmt::format("- x{}: {} of the {} cases drew a non-positive principal moment (1 + N(0, {})) and are "
                              "left out of the Monte Carlo.\n", scale, skipped, cases, 0.01 * scale);
    if (scale == 1.0) {
      lincov_s = std::chrono::duration<double>(t1 - t0).count();
      mc_s = seconds_since(t1);
    }
    progress(fmt::format("x{}: LinCov and a {}-case Monte Carlo", scale, cases));
    for (std::size_t k = 0; k < l.checkpoints.size(); ++k) {
      const LinCovCheckpoint& c = l.checkpoints[k];
      for (int i = 0; i < kSensitivityOutputs; ++i) {
        const double err = std::abs(mine.at(k).value[i] - ref.at(k).value[i]);
        const bool resolved = c.sigma[i] > 100.0 * err;
        const bool linear = i != 12 || c.pointing_error_linear;
        const double ratio = mc[k].sigma[i] > 0.0 ? c.sigma[i] / mc[k].sigma[i] : std::nan("");
        // A linear response leaves the mean at the nominal (to the sample's 1/sqrt(n) sigma); a
        // curved one moves it by about half the curvature times the variance.
        const double offset = mc[k].sigma[i] > 0.0 ? (mc[k].mean[i] - c.nominal[i]) / mc[k].sigma[i] : std::nan("");
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", scale, c.t, mode_name(c.mode),
                           sensitivity_outputs()[i].name, c.nominal[i], err, c.sigma[i], mc[k].mean[i], mc[k].sigma[i],
                           ratio, offset, resolved ? 1 : 0, linear ? 1 : 0);
        if (scale == 0.1) ratio_small[{k, i}] = ratio;
        if (scale == 1.0 && resolved) {
          ++resolved_count;
          if (std::abs(ratio - 1.0) <= 0.1) ++within;
          else {
            // If the excess variance at x1 is second order in the inputs, it falls 100x at x0.1 while
            // LinCov's falls 10x: the ratio there would be 1 / sqrt(1 + (ratio^-2 - 1) / 100).
            const double second_order = 1.0 / std::sqrt(1.0 + (1.0 / (ratio * ratio) - 1.0) / 100.0);
            outside.push_back(fmt::format("{} at {} s ({:.3f}{}, its Monte Carlo mean {:.2f} sigma off the nominal; {:.3f} "
                                          "at x0.1, where second order alone would give {:.3f})",
                                          sensitivity_outputs()[i].name, c.t, ratio, linear ? "" : ", flagged nonlinear",
                                          offset, ratio_small[{k, i}], second_order));
          }
        }
        if (scale == 1.0 && c.final) {
          budget_csv += fmt::format("{},{}", c.t, sensitivity_outputs()[i].name);
          for (int j = 0; j < kSensitivityInputs; ++j) budget_csv += fmt::format(",{}", c.share(i, j));
          budget_csv += "\n";
        }
      }
    }
  }
  md += fmt::format("LinCov against a {}-case Monte Carlo of the same spec, rk4 dt = 1 s, {} s mission ({}).\n\n", cases,
                    tf, machine());
  md += fmt::format("- At x1, {} of the {} outputs (of 13, at each of the checkpoints) whose LinCov 1 sigma is more "
                    "than 100x their integration error have a LinCov 3 sigma within 10 % of the Monte Carlo's",
                    within, resolved_count);
  md += outside.empty() ? ".\n" : fmt::format("; the others: {}.\n", fmt::join(outside, ", "));
  md += fmt::format("- LinCov of the spec: {:.4f} s on one thread; its {}-case Monte Carlo: {:.3f} s on {} threads "
                    "({:.0f}x).\n",
                    lincov_s, cases, mc_s, threads, mc_s / lincov_s);
  md += md_notes;
  write(args, "lincov.csv", csv);
  write(args, "lincov_budget.csv", budget_csv);
  write(args, "lincov.md", md);
  std::fputs(md.c_str(), stdout);

  const std::string data = args.out_dir + "/lincov.csv";
  plot(args, "lincov_ratio.png", fmt::format(R"(set terminal pngcairo size 1100,650 noenhanced
set output @OUT@
set datafile separator ','
set logscale x
set xrange [0.08:40]
set yrange [0:2]
set xtics (0.1, 0.3, 1, 3, 10, 30)
set xlabel 'dispersion scale (x the baseline: 1 deg, 0.05 deg/s, 1 %, 0.1 deg, 1 %)'
set ylabel 'LinCov 3 sigma / Monte Carlo 3 sigma'
set title 'Where the linearisation holds: the final state of the mission'
set key outside right
plot {} 1 with lines dashtype 2 lc rgb 'gray' title 'equal'
)",
                                                           [&] {
                                                             std::string p;
                                                             for (int i = 0; i < kSensitivityOutputs; ++i)
                                                               p += fmt::format(
                                                                   "{} using 1:($2 == {} && strcol(4) eq '{}' ? $9 : 1/0) "
                                                                   "with points pt {} ps 1.5 title '{}', ",
                                                                   quoted(data), tf, sensitivity_outputs()[i].name,
                                                                   1 + i % 13, sensitivity_outputs()[i].name);
                                                             return p;
                                                           }()));
  const std::string bdata = args.out_dir + "/lincov_budget.csv";
  plot(args, "lincov_budget.png", fmt::format(R"(set terminal pngcairo size 1100,650 noenhanced
set output @OUT@
set datafile separator ','
colors = '#1f77b4 #aec7e8 #17becf #ff7f0e #ffbb78 #bcbd22 #2ca02c #98df8a #006400 #d62728 #ff9896 #8c564b #9467bd #c5b0d5'
set style data histograms
set style histogram rowstacked
set style fill solid border -1
set boxwidth 0.8
set yrange [0:1]
set ylabel 'share of the variance'
set title 'Error budget at the end of the mission (x1): each input''s share of each output''s variance'
set xtics rotate by -45
set key outside right
plot for [c=3:16] {} using c:xtic(2) title columnhead(c) lc rgb word(colors, c - 2)
)",
                                                            quoted(bdata)));
  checks.expect(resolved_count > 0, "some outputs are resolved at x1");
  return checks.exit_code();
} catch (const std::exception& e) {
  std::fprintf(stderr, "lincov_study: %s\n", e.what());
  return 1;
}
