find_package(benchmark REQUIRED)

# Google Benchmark timings: RHS, RK4 step, CVODE step (adapter and bare C API), full missions.
add_executable(bench_timing timing.cpp)
target_link_libraries(bench_timing PRIVATE marsatt benchmark::benchmark Boost::headers SUNDIALS::cvodes_static
                      SUNDIALS::arkode_static SUNDIALS::nvecserial_static marsatt_fmt)
target_compile_definitions(bench_timing PRIVATE MARSATT_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

if(MARSATT_BUILD_TESTS)
  # A quick pass of each benchmark under CTest: it must run, nothing about its speed is asserted.
  add_test(NAME bench_timing_quick COMMAND bench_timing --benchmark_min_time=0.001)
endif()

# The studies: each writes CSV, a PNG and a Markdown fragment into docs/results (--out DIR).
foreach(study conservation work_precision reference_rate exact_solution sensitivity_cost lincov_study dual_speed
              batch_speed accuracy_atlas)
  add_executable(study_${study} ${study}.cpp)
  target_link_libraries(study_${study} PRIVATE marsatt_studies marsatt_fmt)
  target_compile_definitions(study_${study} PRIVATE MARSATT_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
  if(MARSATT_BUILD_TESTS)
    add_test(NAME study_${study}_quick COMMAND study_${study} --quick --out ${CMAKE_CURRENT_BINARY_DIR}/quick)
    set_tests_properties(study_${study}_quick PROPERTIES FIXTURES_REQUIRED quickdir)
  endif()
endforeach()
# the independent long-double truth lives with the tests (tests/independent/)
target_include_directories(study_exact_solution PRIVATE ${PROJECT_SOURCE_DIR}/tests)
if(MARSATT_BUILD_TESTS)
  add_test(NAME study_quick_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/quick)
  set_tests_properties(study_quick_dir PROPERTIES FIXTURES_SETUP quickdir)
  # The sensitivity and LinCov studies' CSV columns against their definitions (check_columns.py)
  if(Python3_EXECUTABLE)
    add_test(NAME study_columns COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_columns.py
                                        ${CMAKE_CURRENT_BINARY_DIR}/quick)
    set_tests_properties(study_sensitivity_cost_quick study_lincov_study_quick PROPERTIES FIXTURES_SETUP studycsv)
    set_tests_properties(study_columns PROPERTIES FIXTURES_REQUIRED "quickdir;studycsv")
    # The atlas's rk4 cases and 3-sigma per step, recomputed by an independent NumPy RK4
    add_test(NAME study_atlas_independent COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/independent/atlas_rk4.py
                                                  ${CMAKE_CURRENT_BINARY_DIR}/quick)
    set_tests_properties(study_accuracy_atlas_quick PROPERTIES FIXTURES_SETUP atlascsv)
    set_tests_properties(study_atlas_independent PROPERTIES FIXTURES_REQUIRED "quickdir;atlascsv")
  endif()
endif()

# Start-up: a paired whole-process timer and its hello-world baseline (benchmarks/startup.sh).
add_executable(startup_timer startup_timer.cpp)
add_executable(startup_hello startup_hello.cpp)
# What each part of the old start-up cost: the hello world loading Open MPI, loading the shared
# libraries marsatt used to load besides (SUNDIALS x3, toml++, fmt), and with the C++ runtime
# linked in, as marsatt now has it.
if(TARGET MPI::MPI_CXX)
  add_executable(startup_hello_mpi startup_hello.cpp)
  target_link_libraries(startup_hello_mpi PRIVATE MPI::MPI_CXX)
  target_link_options(startup_hello_mpi PRIVATE -Wl,--no-as-needed)
endif()
add_executable(startup_hello_libs startup_hello.cpp)
target_link_libraries(startup_hello_libs PRIVATE SUNDIALS::cvodes_shared SUNDIALS::arkode_shared
                      SUNDIALS::nvecserial_shared tomlplusplus::tomlplusplus fmt::fmt)
target_link_options(startup_hello_libs PRIVATE -Wl,--no-as-needed)
add_executable(startup_hello_static_runtime startup_hello.cpp)
target_link_options(startup_hello_static_runtime PRIVATE -static-libstdc++ -static-libgcc)
if(MARSATT_BUILD_TESTS)
  add_test(NAME startup_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/startup.sh ${PROJECT_BINARY_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/quick/startup.txt 3)
  set_tests_properties(startup_quick PROPERTIES FIXTURES_REQUIRED quickdir)
endif()
