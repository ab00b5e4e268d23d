// The batch kernel for neon64, compiled for that instruction set alone (lib/CMakeLists.txt).
#include "kernel.hpp"

namespace marsatt::batch {
template Outcome run_lanes<xsimd::neon64>(const Job& job);
}  // namespace marsatt::batch
