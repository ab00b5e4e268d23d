#pragma once
// The batch engine's kernel (private to lib/src/batch): simulate()'s sampled loop (simulation.cpp)
// with the state of W cases in the lanes of one number type, Lane<A>, through the equations and
// the stepper every other number type uses (equations.hpp, integrators/rk_stepper.hpp).
//
// Included only by the per-target sources (kernel_<target>.cpp), each compiled for its
// instruction set. Nothing here may instantiate code that is not lane code: a template over
// double instantiated in a source built for AVX-512 is the same symbol as the baseline's, and the
// linker may keep either (tests/batch_symbols.sh checks the linked programs for it).
#include <cmath>

#include "../integrators/rk_stepper.hpp"
#include "lanes.hpp"
#include "kernel_api.hpp"

namespace marsatt::batch {

// The structs a kernel shares with the rest of marsatt have one layout in every source: Eigen
// aligns fixed-size matrices by the instruction set (16, 32, 64 bytes) unless its SIMD is off.
static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == 0, "marsatt builds with EIGEN_DONT_VECTORIZE (lib/CMakeLists.txt)");

namespace detail {

template <class A, class F>
Lane<A> gather(const Job& job, const F& get) {
  constexpr int W = Lane<A>::width;
  alignas(64) double a[W];
  for (int l = 0; l < W; ++l) a[l] = get(job.cases[l < job.n ? l : 0]);  // an unused lane runs case 0 again
  return Lane<A>::load(a);
}

template <class A, class Stepper>
Outcome sampled_loop(const Job& job, const eq::StateT<Lane<A>>& x0, const Lane<A>& K, const Lane<A>& P,
                     Stepper& stepper, double dt) {
  using T = Lane<A>;
  constexpr int W = T::width;
  const SimulationConfig& cfg = *job.cfg;
  const double tc = cfg.control_period_s, tf = cfg.final_time_s;
  const long long every = whole_multiple(cfg.output_interval_s, tc);
  const auto n_periods = static_cast<long long>(std::ceil(tf / tc - 1e-9));
  Outcome out;
  if (job.n_instants != n_periods + 1) {
    out.finite = false;  // not this run's guidance: the caller's error, run it scalar
    return out;
  }
  stepper.reset(x0);
  long long until_sample = 0;
  alignas(64) double x_rows[6 * W], s_rows[3 * W];
  for (long long k = 0;; ++k) {
    const Instant& g = job.instants[k];
    const eq::StateT<T>& x = stepper.state();
    for (int i = 0; i < 6; ++i)
      if (!all_finite(x[i])) {
        out.finite = false;
        return out;
      }
    const eq::Mat3T<T> dcm_BN = eq::mrp_to_dcm<T>(x.template head<3>());
    const eq::TrackingErrorT<T> e = eq::tracking_error_from_dcm<T>(dcm_BN, x.template tail<3>(), g.ref);
    eq::Vec3T<T> u = eq::Vec3T<T>::Zero();
    if (cfg.law == ControlLaw::pd) u = eq::pd_torque<T>(K, P, e);
    if (cfg.law == ControlLaw::constant) u = cfg.constant_torque_B.cast<T>();
    for (int i = 0; i < 3; ++i)
      if (!all_finite(u[i])) {
        out.finite = false;
        return out;
      }
    const bool done = k >= n_periods;
    if (until_sample == 0 || done) {
      for (int i = 0; i < 6; ++i) x[i].store(x_rows + i * W);
      for (int i = 0; i < 3; ++i) e.sigma_BR[i].store(s_rows + i * W);
      job.sink->sample(g.t, g.mode, x_rows, s_rows, W);
      until_sample = every;
    }
    --until_sample;
    if (done) break;
    const double t_end = std::min(static_cast<double>(k + 1) * tc, tf);
    out.steps += StepPlan::of(t_end - g.t, dt).steps();
    stepper.advance(u, g.t, t_end);
  }
  return out;
}

}  // namespace detail

// flatten: the whole run inlined into one function, so that the lanes stay in registers across the
// equations (measured: 1.5x faster than the compiler's own inlining choices).
template <class A>
__attribute__((flatten)) Outcome run_lanes(const Job& job) {
  using T = Lane<A>;
  Body<T> body;
  body.diagonal = job.diagonal;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      body.inertia(i, j) = detail::gather<A>(job, [&](const Case& c) { return c.inertia(i, j); });
      body.inertia_inv(i, j) = detail::gather<A>(job, [&](const Case& c) { return c.inertia_inv(i, j); });
    }
  eq::StateT<T> x0;
  for (int i = 0; i < 6; ++i) x0[i] = detail::gather<A>(job, [&](const Case& c) { return c.x0[i]; });
  const T K = detail::gather<A>(job, [](const Case& c) { return c.K; });
  const T P = detail::gather<A>(job, [](const Case& c) { return c.P; });
  const IntegratorConfig& ic = *job.ic;
  if (ic.kind == IntegratorKind::erk) {
    RkStepper<T, true> s(ic, body);
    Outcome o = detail::sampled_loop<A>(job, x0, K, P, s, ic.erk.dt_s);
    o.rhs_evals = o.steps * s.evals_per_step();
    return o;
  }
  RkStepper<T, false> s(ic, body);
  Outcome o = detail::sampled_loop<A>(job, x0, K, P, s, ic.rk4.dt_s);
  o.rhs_evals = o.steps * 4;
  return o;
}

}  // namespace marsatt::batch
