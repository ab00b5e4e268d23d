// The dual runs of rk4, for AVX2 or the baseline and for AVX-512 (loop.hpp).
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p, RkStepper<D, false>& s) {
  return run_chosen(cfg, p, s);
}

#if MARSATT_HAS_WIDE_DUAL
std::vector<CheckpointT<DWide>> run_dual(const SimulationConfig& cfg, const Params<DWide>& p, RkStepper<DWide, false>& s) {
  return run_avx512(cfg, p, s);
}
#endif

}  // namespace marsatt::sensitivity_detail
