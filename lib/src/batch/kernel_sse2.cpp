// The batch kernel for sse2, compiled for that instruction set alone (lib/CMakeLists.txt).
#include "kernel.hpp"

namespace marsatt::batch {
template Outcome run_lanes<xsimd::sse2>(const Job& job);
}  // namespace marsatt::batch
