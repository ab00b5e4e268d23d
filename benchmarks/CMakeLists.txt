find_package(benchmark REQUIRED)

# Google Benchmark timings: RHS, RK4 step, CVODE step (adapter and bare C API), full missions.
add_executable(bench_timing timing.cpp)
target_link_libraries(bench_timing PRIVATE marsatt benchmark::benchmark SUNDIALS::cvode SUNDIALS::nvecserial)
target_compile_definitions(bench_timing PRIVATE MARSATT_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

if(MARSATT_BUILD_TESTS)
  # A quick pass of each benchmark under CTest: it must run, nothing about its speed is asserted.
  add_test(NAME bench_timing_quick COMMAND bench_timing --benchmark_min_time=0.001)
endif()
