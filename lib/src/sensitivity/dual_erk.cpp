// The dual run of erk (every table: 7, 8 and 13 stages), cloned for the widest vector unit (loop.hpp).
#include "loop.hpp"

namespace marsatt::sensitivity_detail {

MARSATT_WIDEST_VECTORS std::vector<CheckpointT<D>> run_dual(const SimulationConfig& cfg, const Params<D>& p,
                                                            RkStepper<D, true>& s) {
  return run<D>(cfg, p, s);
}

}  // namespace marsatt::sensitivity_detail
