// Timing benchmarks (Google Benchmark). Run:
//   build/benchmarks/bench_timing --benchmark_out=docs/results/timing.json --benchmark_out_format=json
// The context printed first names the machine; the build type is added below.
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "marsatt/integrators/cvode.hpp"
#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators/rk4.hpp"
#include "marsatt/simulation.hpp"

using namespace marsatt;

namespace {
const RigidBody body(capstone_inertia());

void BM_Rhs(benchmark::State& st) {
  State x = capstone_initial_state();
  const Vec3 u(1e-3, -2e-3, 5e-4);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    State d = body.derivative(x, u);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_Rhs);

void BM_Rk4Step(benchmark::State& st) {
  Rk4Integrator rk(body, {1.0});
  rk.reset(0.0, capstone_initial_state());
  double t = 0.0;
  for (auto _ : st) {
    t += 1.0;
    rk.advance(t);
    benchmark::DoNotOptimize(rk.state());
  }
  st.counters["steps"] = static_cast<double>(rk.stats().steps);
}
BENCHMARK(BM_Rk4Step);

// The torque-free run from 0 to 6500 s in one call, per CVODE step.
void BM_CvodeTorqueFree(benchmark::State& st) {
  CvodeSettings s;
  s.rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
  CvodeIntegrator cv(body, s);
  long long steps = 0, rhs = 0;
  for (auto _ : st) {
    cv.reset(0.0, capstone_initial_state());
    cv.advance(6500.0);
    steps += cv.stats().steps;
    rhs += cv.stats().rhs_evals;
  }
  st.counters["steps_per_run"] = static_cast<double>(cv.stats().steps);
  st.counters["rhs_per_run"] = static_cast<double>(cv.stats().rhs_evals);
  st.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate |
                                                                               benchmark::Counter::kInvert);
  (void)rhs;
}
BENCHMARK(BM_CvodeTorqueFree)->Arg(10)->Arg(12)->Unit(benchmark::kMillisecond);

// The same problem through the bare C API (no switching, no adapter): the adapter's overhead.
int bare_rhs(realtype, N_Vector y, N_Vector yd, void*) {
  const Eigen::Map<const State> x(N_VGetArrayPointer(y));
  Eigen::Map<State>(N_VGetArrayPointer(yd)) = body.derivative(x, Vec3::Zero());
  return 0;
}
int bare_root(realtype, N_Vector y, realtype* g, void*) {
  const double* p = N_VGetArrayPointer(y);
  g[0] = p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - 1.0;
  return 0;
}
void BM_CvodeBareC(benchmark::State& st) {
  const double rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(6, ctx), atol = N_VNew_Serial(6, ctx);
  for (int i = 0; i < 6; ++i) NV_Ith_S(atol, i) = i < 3 ? rtol * 1e-2 : rtol * 1e-4;
  Eigen::Map<State>(N_VGetArrayPointer(y)) = capstone_initial_state();
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  CVodeInit(mem, bare_rhs, 0.0, y);
  CVodeSVtolerances(mem, rtol, atol);
  CVodeSetMaxNumSteps(mem, 100000);
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
  CVodeSetNonlinearSolver(mem, nls);
  CVodeRootInit(mem, 1, bare_root);
  int dir = 1;
  CVodeSetRootDirection(mem, &dir);
  long long steps = 0;
  long int last = 0;
  for (auto _ : st) {
    Eigen::Map<State>(N_VGetArrayPointer(y)) = capstone_initial_state();
    CVodeReInit(mem, 0.0, y);
    double t = 0.0;
    long int n = 0;
    while (t < 6500.0) {
      CVodeSetStopTime(mem, 6500.0);
      const int flag = CVode(mem, 6500.0, y, &t, CV_NORMAL);
      long int k = 0;
      CVodeGetNumSteps(mem, &k);
      n += k;
      if (flag == CV_ROOT_RETURN) {
        double* p = N_VGetArrayPointer(y);
        const double s2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        for (int i = 0; i < 3; ++i) p[i] = -p[i] / s2;
        CVodeReInit(mem, t, y);
      } else if (flag < 0) {
        st.SkipWithError("CVode failed");
        break;
      }
    }
    steps += n;
    last = n;
  }
  st.counters["steps_per_run"] = static_cast<double>(last);
  st.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate |
                                                                               benchmark::Counter::kInvert);
  SUNNonlinSolFree(nls);
  CVodeFree(&mem);
  N_VDestroy(atol);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}
BENCHMARK(BM_CvodeBareC)->Arg(10)->Arg(12)->Unit(benchmark::kMillisecond);

// The 6500 s mission with sampled control (1 s hold), recording every second.
void BM_Mission(benchmark::State& st) {
  const SimulationConfig cfg;
  std::unique_ptr<Integrator> integ;
  if (st.range(0) == 0) integ = std::make_unique<Rk4Integrator>(body, Rk4Settings{});
  else {
    CvodeSettings s;
    s.rtol = std::pow(10.0, -static_cast<double>(st.range(0)));
    integ = std::make_unique<CvodeIntegrator>(body, s);
  }
  long long rhs = 0;
  for (auto _ : st) {
    SimulationResult r = simulate(cfg, *integ);
    rhs = r.stats.rhs_evals;
    benchmark::DoNotOptimize(r);
  }
  st.SetLabel(st.range(0) == 0 ? "rk4 dt=1s" : "cvode adams rtol=1e-" + std::to_string(st.range(0)));
  st.counters["rhs_evals"] = static_cast<double>(rhs);
}
BENCHMARK(BM_Mission)->Arg(0)->Arg(10)->Arg(12)->Unit(benchmark::kMillisecond);

// The RK4 mission again, recording every N s (1: every step, as above; 6500: start and end only):
// how much of the mission's cost is the recording rather than the control loop and RK4.
void BM_MissionRk4Recording(benchmark::State& st) {
  SimulationConfig cfg;
  cfg.output_interval_s = static_cast<double>(st.range(0));
  Rk4Integrator integ(body, Rk4Settings{});
  std::size_t samples = 0;
  for (auto _ : st) {
    SimulationResult r = simulate(cfg, integ);
    samples = r.samples.size();
    benchmark::DoNotOptimize(r);
  }
  st.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_MissionRk4Recording)->Arg(1)->Arg(10)->Arg(6500)->Unit(benchmark::kMillisecond);

// One evaluation of the exact Euler-Poinsot state (elliptic functions and integrals).
void BM_ExactSolution(benchmark::State& st) {
  const EulerPoinsot ep(capstone_inertia(), capstone_initial_state());
  double t = 0.0;
  for (auto _ : st) {
    t += 1.0;
    State x = ep.state(t);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_ExactSolution);

}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("marsatt_build_type", MARSATT_BUILD_TYPE);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
