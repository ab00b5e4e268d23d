// The dual run of splitting lp2 and lp4, cloned for the widest vector unit (loop.hpp).
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

MARSATT_WIDEST_VECTORS std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p,
                                                            SplitStepper<D>& s) {
  return run<D>(cfg, p, s);
}

}  // namespace marsatt::sensitivity_detail
