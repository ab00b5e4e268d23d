// The dual runs of splitting lp2 and lp4, for AVX2 or the baseline and for AVX-512 (loop.hpp).
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, SplitStepper<D>& s) {
  return run_chosen(cfg, p, s);
}

#if MARSATT_HAS_WIDE_DUAL
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, SplitStepper<DWide>& s) {
  return run_avx512(cfg, p, s);
}
#endif

}  // namespace marsatt::sensitivity_detail
