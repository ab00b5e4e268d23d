// The batch kernel for avx512f, compiled for that instruction set alone (lib/CMakeLists.txt).
#include "kernel.hpp"

namespace marsatt::batch {
template Outcome run_lanes<xsimd::avx512f>(const Job& job);
}  // namespace marsatt::batch
