// Timing benchmarks (Google Benchmark). Run:
//   build/benchmarks/bench_timing --benchmark_out=docs/results/timing.json --benchmark_out_format=json
// The context printed first names the machine; the build type is added below.
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher_dirk.h>
#include <arkode/arkode_butcher_erk.h>
#include <benchmark/benchmark.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "marsatt/euler_poinsot.hpp"
#include "marsatt/integrators.hpp"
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

// The integrator configurations the benchmarks sweep, by index (benchmark arguments are integers).
IntegratorConfig config(int index) {
  IntegratorConfig c;
  switch (index) {
    case 0: break;  // rk4 dt = 1 s
    case 1: c.kind = IntegratorKind::erk, c.erk.method = ErkMethod::dopri5; break;
    case 2: c.kind = IntegratorKind::erk, c.erk.method = ErkMethod::verner6; break;
    case 3: c.kind = IntegratorKind::erk, c.erk.method = ErkMethod::fehlberg8; break;
    case 4: c.kind = IntegratorKind::cvode, c.cvode.rtol = 1e-12; break;
    case 5: c.kind = IntegratorKind::arkode, c.arkode.rtol = 1e-12; break;
    case 6: c.kind = IntegratorKind::cvode, c.cvode.rtol = 1e-10; break;
    case 7: c.kind = IntegratorKind::arkode, c.arkode.rtol = 1e-10; break;
    case 8: c.kind = IntegratorKind::erk, c.erk.method = ErkMethod::fehlberg8, c.erk.dt_s = 2.0; break;
    case 9: c.kind = IntegratorKind::splitting, c.splitting.method = SplittingMethod::lp2; break;
    case 10: c.kind = IntegratorKind::splitting, c.splitting.method = SplittingMethod::lp4; break;
    default: c.kind = IntegratorKind::splitting, c.splitting.method = SplittingMethod::exact; break;
  }
  return c;
}

// One fixed 1 s step with a held input: the cost per step of rk4 and each erk table, and the
// RHS evaluations per step (the RHS's share of a step is rhs_per_step x BM_Rhs / this time).
void BM_Step(benchmark::State& st) {
  const IntegratorConfig ic = config(static_cast<int>(st.range(0)));
  auto integ = make_integrator(ic, body);
  integ->reset(0.0, capstone_initial_state());
  integ->hold_input(Vec3(1e-4, -2e-4, 5e-5));
  double t = 0.0;
  for (auto _ : st) {
    t += 1.0;
    integ->advance(t);
    benchmark::DoNotOptimize(integ->state());
  }
  st.SetLabel(ic.label());
  st.counters["rhs_per_step"] =  // splitting: none (its flows are rotations)
      static_cast<double>(integ->stats().rhs_evals) / static_cast<double>(integ->stats().steps);
}
BENCHMARK(BM_Step)->DenseRange(0, 3)->DenseRange(9, 11);

// A peer a user could pick instead: Boost.Odeint's Fehlberg 7(8) stepper (13 stages, all
// evaluated) on the same right-hand side, one 1 s step per iteration.
void BM_OdeintFehlberg78Step(benchmark::State& st) {
  namespace odeint = boost::numeric::odeint;
  odeint::runge_kutta_fehlberg78<State, double, State, double, odeint::vector_space_algebra> stepper;
  const Vec3 u(1e-4, -2e-4, 5e-5);
  auto f = [&u](const State& x, State& dxdt, double) { dxdt = body.derivative(x, u); };
  State x = capstone_initial_state();
  double t = 0.0;
  for (auto _ : st) {
    stepper.do_step(f, x, t, 1.0);
    t += 1.0;
    benchmark::DoNotOptimize(x);
  }
  st.SetLabel("boost odeint runge_kutta_fehlberg78 dt=1s");
}
BENCHMARK(BM_OdeintFehlberg78Step);

// The torque-free 6500 s run in one advance: rk4 and erk at 1 s, and fehlberg8 at 2 s (errors
// in the work-precision study: rk4 5.5e-7 rad, verner6 3.8e-11, fehlberg8 at 2 s 3e-13).
void BM_TorqueFree(benchmark::State& st) {
  const IntegratorConfig ic = config(static_cast<int>(st.range(0)));
  auto integ = make_integrator(ic, body);
  for (auto _ : st) {
    integ->reset(0.0, capstone_initial_state());
    integ->advance(6500.0);
    benchmark::DoNotOptimize(integ->state());
  }
  st.SetLabel(ic.label());
}
BENCHMARK(BM_TorqueFree)->DenseRange(0, 3)->DenseRange(8, 10)->Unit(benchmark::kMillisecond);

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

// The 6500 s mission with sampled control (1 s hold), recording every second (arg 1 = 1) or
// only at start and end (arg 1 = 0: the integrators' and control loop's cost alone).
void BM_Mission(benchmark::State& st) {
  SimulationConfig cfg;
  if (st.range(1) == 0) cfg.output_interval_s = cfg.final_time_s;
  const IntegratorConfig ic = config(static_cast<int>(st.range(0)));
  auto integ = make_integrator(ic, body);
  long long rhs = 0;
  for (auto _ : st) {
    Recorder rec;  // arg 1 = 1: every sample kept in memory, as the studies and bindings keep them
    SimulationResult r = simulate(cfg, *integ, st.range(1) == 0 ? nullptr : &rec);
    rhs = r.stats.rhs_evals;
    benchmark::DoNotOptimize(r);
  }
  st.SetLabel(ic.label() + (st.range(1) == 0 ? ", 2 samples" : ", 6501 samples"));
  st.counters["rhs_evals"] = static_cast<double>(rhs);
}
BENCHMARK(BM_Mission)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7, 9, 10}, {0, 1}})->Unit(benchmark::kMillisecond);

// ARKODE through the bare C API against the adapter, on the same job: torque-free 6500 s in
// 1 s segments with a Reset each (an input that changes every second, as the mission's does),
// MRP switch after each step in one-step mode. The difference is the adapter's overhead.
int bare_rhs_u(realtype, N_Vector y, N_Vector yd, void* u) {
  const Eigen::Map<const State> x(N_VGetArrayPointer(y));
  Eigen::Map<State>(N_VGetArrayPointer(yd)) = body.derivative(x, *static_cast<const Vec3*>(u));
  return 0;
}
constexpr double kTinyTorque = 1e-12;  // N m: changes every second, moves nothing measurable
void BM_ArkodeSegments(benchmark::State& st) {
  const double rtol = 1e-12;
  const bool bare = st.range(0) == 1;
  ArkodeSettings as;
  as.rtol = rtol;
  as.method = ErkMethod::fehlberg8;
  ArkodeIntegrator adapter(body, as);
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(6, ctx), atol = N_VNew_Serial(6, ctx);
  for (int i = 0; i < 6; ++i) NV_Ith_S(atol, i) = i < 3 ? rtol * 1e-2 : rtol * 1e-4;
  Vec3 u = Vec3::Zero();
  void* mem = ARKStepCreate(bare_rhs_u, nullptr, 0.0, y, ctx);
  ARKStepSetTableNum(mem, ARKODE_DIRK_NONE, ARKODE_FEHLBERG_13_7_8);
  ARKStepSVtolerances(mem, rtol, atol);
  ARKStepSetUserData(mem, &u);
  ARKStepSetInterpolantDegree(mem, 5);
  long long steps = 0;
  for (auto _ : st) {
    if (!bare) {
      adapter.reset(0.0, capstone_initial_state());
      for (int k = 1; k <= 6500; ++k) {
        adapter.hold_input(Vec3(k % 2 ? kTinyTorque : -kTinyTorque, 0.0, 0.0));
        adapter.advance(k);
      }
      steps = adapter.stats().steps;
      benchmark::DoNotOptimize(adapter.state());
      continue;
    }
    Eigen::Map<State>(N_VGetArrayPointer(y)) = capstone_initial_state();
    ARKStepReInit(mem, bare_rhs_u, nullptr, 0.0, y);
    double t = 0.0;
    for (int k = 1; k <= 6500; ++k) {
      u = Vec3(k % 2 ? kTinyTorque : -kTinyTorque, 0.0, 0.0);
      if (k > 1) ARKStepReset(mem, t, y);
      ARKStepSetStopTime(mem, k);
      while (t < k) {
        const int flag = ARKStepEvolve(mem, k, y, &t, ARK_ONE_STEP);
        if (flag < 0) {
          st.SkipWithError("ARKStepEvolve failed");
          break;
        }
        double* p = N_VGetArrayPointer(y);
        const double s2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        if (s2 > 1.0) {
          for (int i = 0; i < 3; ++i) p[i] = -p[i] / s2;
          ARKStepReset(mem, t, y);
        }
        if (flag == ARK_TSTOP_RETURN) t = k;
      }
    }
    long int n = 0;
    ARKStepGetNumSteps(mem, &n);
    steps = n;
  }
  st.SetLabel(bare ? "bare ARKStep C API" : "ArkodeIntegrator adapter");
  st.counters["steps_per_run"] = static_cast<double>(steps);
  ARKStepFree(&mem);
  N_VDestroy(atol);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}
BENCHMARK(BM_ArkodeSegments)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The RK4 mission again, recording every N s (1: every step, as above; 6500: start and end only):
// how much of the mission's cost is the recording rather than the control loop and RK4.
void BM_MissionRk4Recording(benchmark::State& st) {
  SimulationConfig cfg;
  cfg.output_interval_s = static_cast<double>(st.range(0));
  Rk4Integrator integ(body, Rk4Settings{});
  std::size_t samples = 0;
  for (auto _ : st) {
    Recording r = simulate_recorded(cfg, integ);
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
