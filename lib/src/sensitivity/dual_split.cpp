// The dual runs of splitting lp2 and lp4, for AVX2 (and the baseline) and for AVX-512 (loop.hpp).
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

MARSATT_DUAL_AVX2 std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p,
                                                       SplitStepper<D>& s) {
  return run<D>(cfg, p, s);
}

#if MARSATT_HAS_WIDE_DUAL
MARSATT_DUAL_AVX512 std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p,
                                                             SplitStepper<DWide>& s) {
  return run<DWide>(cfg, p, s);
}
#endif

}  // namespace marsatt::sensitivity_detail
