// The dual runs in chunks of 4 (D) of every method: rk4, erk (every table: 7, 8 and 13 stages),
// splitting lp2 and lp4, each on AVX2 where the machine has it, else on the baseline (loop.hpp).
// One translation unit per width, not per method: D's templates (the equations, the mission, the
// loop) are instantiated once for the three methods (docs/reliability.md, "Build cost").
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, RkStepper<D, false>& s) {
  return run_chosen(cfg, p, s);
}
std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, RkStepper<D, true>& s) {
  return run_chosen(cfg, p, s);
}
std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, SplitStepper<D>& s) {
  return run_chosen(cfg, p, s);
}

}  // namespace marsatt::sensitivity_detail
