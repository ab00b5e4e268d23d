#pragma once
// The batch engine: W cases of one sampled-control run in lockstep, one case per SIMD lane, with
// the bits of the scalar run (simulate() with rk4 or erk) of each case.
//
// What the cases share is computed once, outside the lanes: the control instants, the mode and
// the reference frame at each (the guidance: the orbits are the same for every case). What is
// each case's own runs in the lanes: the state, inertia, gains, tracking error, PD law, the RK
// stages and the MRP switch. The lanes are xsimd's batch<double, Arch>, dispatched at run time to
// the widest target the machine has (AVX-512: 8, AVX2: 4, SSE2 or NEON: 2).
#include <string>
#include <vector>

#include "marsatt/integrators.hpp"
#include "marsatt/simulation.hpp"

namespace marsatt::batch {

/// One case: its initial state (in the start set, as simulate() makes it), body and gains.
struct Case {
  State x0 = State::Zero();
  Mat3 inertia = Mat3::Identity(), inertia_inv = Mat3::Identity();
  double K = 0.0, P = 0.0;
};

/// A control instant's guidance: the same for every case of a batch.
struct Instant {
  double t = 0.0;
  Mode mode = Mode::sun;
  Reference ref;
};

/// The guidance of a run: every control instant of cfg (simulate()'s instants, modes and frames),
/// made once and shared by every batch of that run.
std::vector<Instant> guidance(const SimulationConfig& cfg);

/// Where a batch hands each recorded sample: its time and mode, and per lane the state x (6 rows
/// of `width` doubles: x[i * width + lane]) and the tracking error sigma_BR (3 rows likewise).
class LaneSink {
 public:
  virtual ~LaneSink() = default;
  virtual void sample(double t, Mode mode, const double* x, const double* sigma_BR, int width) = 0;
};

/// Whether simulate(cfg) with this integrator runs in the batch engine: sampled control with
/// rk4 (without the stage-switch slip) or erk, and neither of the sampled loop's slips.
bool batchable(const SimulationConfig& cfg, const IntegratorConfig& ic);

/// The lane counts this machine runs, widest first (the first is the default), and the target's
/// name for each ("avx512f", "avx2", "sse2", "neon64").
const std::vector<int>& widths();
std::string target_name(int width);

struct Outcome {
  bool finite = true;    ///< false: a lane's state or torque left the finite numbers (run it scalar for the error)
  long long steps = 0;   ///< steps per case, as the scalar integrator counts them
  long long rhs_evals = 0;
};

/// Runs cases[0, n) (n <= width) of the batchable run (cfg, ic), all with the same diagonal()
/// inertia property, through `instants` (guidance(cfg)), handing each recorded sample to `sink`.
/// width: one of widths(); 0 for the widest.
Outcome run(const SimulationConfig& cfg, const IntegratorConfig& ic, bool diagonal, const Case* cases, int n,
            const std::vector<Instant>& instants, LaneSink& sink, int width = 0);

}  // namespace marsatt::batch
