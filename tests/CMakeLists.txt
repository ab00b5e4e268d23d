find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(marsatt_tests
  test_main.cpp
  test_kinematics.cpp
  test_frames.cpp
  test_dynamics.cpp
  test_control.cpp
  test_cvode.cpp
  test_scenario.cpp
  test_euler_poinsot.cpp
  test_erk.cpp
  test_app.cpp
  test_splitting.cpp
  test_sinks.cpp
  test_sweep.cpp
)
target_link_libraries(marsatt_tests PRIVATE marsatt_studies marsatt_cli_parts Catch2::Catch2)
# GCC 12 with the sanitizers warns about std::regex inside Catch2's own main (a known false
# positive of -Wmaybe-uninitialized in libstdc++), not about our code.
set_source_files_properties(test_main.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
catch_discover_tests(marsatt_tests)

# End-to-end tests of the command line (bash, against the built binary).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:marsatt_cli>
         ${CMAKE_CURRENT_SOURCE_DIR}/data)

# End-to-end tests of `marsatt sweep` (threads, MPI ranks when built with MPI, bad specs).
if(TARGET marsatt_mpi)
  set(marsatt_sweep_mpi $<TARGET_FILE:marsatt_mpi>)
else()
  set(marsatt_sweep_mpi OFF)
endif()
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:marsatt_cli>
         ${CMAKE_CURRENT_SOURCE_DIR}/data ${marsatt_sweep_mpi})
# AddressSanitizer reserves terabytes of address space: the test's ulimit -v check skips there.
if(MARSATT_SANITIZE)
  set_tests_properties(cli_sweep PROPERTIES ENVIRONMENT "MARSATT_SANITIZED=1")
endif()

# End-to-end tests of `marsatt validate` (verdicts, diagnoses, bad input).
# The independent solution it feeds to validate is Python with NumPy (python3-numpy).
find_package(Python3 COMPONENTS Interpreter)
add_test(NAME cli_validate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_test.sh $<TARGET_FILE:marsatt_cli>)
set_tests_properties(cli_validate PROPERTIES ENVIRONMENT "PYTHON=${Python3_EXECUTABLE}")
