# Shared by the benchmark scripts (sourced): the lines that say where a figure was measured.
#   machine_line                 "# machine: CPU, N cores, kernel"
#   build_type BUILD_DIR         the build type CMake was configured with
machine_line() {
  echo "# machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, $(uname -r)"
}
build_type() {
  grep -m1 CMAKE_BUILD_TYPE: "$1/CMakeCache.txt" | cut -d= -f2
}
