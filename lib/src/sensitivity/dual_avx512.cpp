// The dual runs in chunks of 8 (DWide) of rk4, erk and splitting, for AVX-512, called only where
// the machine has it (loop.hpp); nothing where there are no wide runs (MARSATT_HAS_WIDE_DUAL).
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

#if MARSATT_HAS_WIDE_DUAL
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, RkStepper<DWide, false>& s) {
  return run_avx512(cfg, p, s);
}
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, RkStepper<DWide, true>& s) {
  return run_avx512(cfg, p, s);
}
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, SplitStepper<DWide>& s) {
  return run_avx512(cfg, p, s);
}
#endif

}  // namespace marsatt::sensitivity_detail
