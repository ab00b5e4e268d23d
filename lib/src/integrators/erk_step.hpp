#pragma once
// The fixed-step explicit RK step on a Butcher table, for a state of any number type (private:
// erk.cpp and the sensitivities share it).
#include <array>

#include "marsatt/integrators/erk.hpp"

namespace marsatt {

/// One explicit RK step of x_dot = f(t, x) with a table of S stages already scaled by the
/// step (hA, hb, hc). Each stage k_j, once made, is added at once into the stage values of
/// every later stage that uses it (y_i += h a_ij k_j, y_i starting at x): the stage values are
/// independent sums, so their additions overlap, and the chain from k_j to the next stage's
/// RHS is one multiply-add, as in RK4. The loops have compile-time bounds (unrolled); zero
/// coefficients and unneeded stages are skipped.
template <int S, class F, class X>
X erk_step(const ButcherTable& scaled, const F& f, double t, const X& x) {
  std::array<X, S> y;  // y[i] = x + sum_{j<i} h a_ij k_j, complete when stage i starts
  for (X& yi : y) yi = x;
  X out = x;
  for (int j = 0; j < S; ++j) {
    if (!scaled.needed[j]) continue;
    const X k = f(t + scaled.c[j], y[j]);
    for (int i = j + 1; i < S; ++i)
      if (scaled.needed[i] && scaled.A[i][j] != 0.0) y[i] += scaled.A[i][j] * k;
    if (scaled.b[j] != 0.0) out += scaled.b[j] * k;
  }
  return out;
}

/// The table with h folded into b, c and A (erk.cpp: out of line, so that no source built for
/// another instruction set compiles a copy of its own; src/batch/kernel.hpp).
ButcherTable scaled_by(const ButcherTable& t, double h);

/// Throws std::logic_error: no erk kernel for this stage count.
[[noreturn]] void no_erk_kernel(int stages);

}  // namespace marsatt
