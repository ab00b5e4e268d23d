// The batch kernel for avx2, compiled for that instruction set alone (lib/CMakeLists.txt).
#include "kernel.hpp"

namespace marsatt::batch {
template Outcome run_lanes<xsimd::avx2>(const Job& job);
}  // namespace marsatt::batch
