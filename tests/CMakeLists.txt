find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 program per test file, all on one compiled main: a mutation (scripts/mutants)
# rebuilds only the program of the test that kills it, and a core header's mutation only the core.
add_library(marsatt_catch_main OBJECT test_main.cpp)
target_link_libraries(marsatt_catch_main PRIVATE Catch2::Catch2)
# GCC 12 with the sanitizers warns about std::regex inside Catch2's own main (a known false
# positive of -Wmaybe-uninitialized in libstdc++), not about our code.
# -O1: the runner's own code (Catch2's main, its reporters and command line) was the suite's costliest
# compile at -O3 (32 s of CPU, scripts/build-times); the tests' code keeps the build type's flags.
set_source_files_properties(test_main.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-O1")
# Under the sanitizers (10 to 30 times slower) a test may run its slowest numerics at a smaller size
# (MARSATT_SANITIZED, read by the test, which says what it keeps); the plain build runs them whole.
set(marsatt_sanitized_env "")
if(MARSATT_SANITIZE OR MARSATT_FUZZ)
  set(marsatt_sanitized_env ENVIRONMENT MARSATT_SANITIZED=1)
endif()
function(marsatt_test_program unit)
  add_executable(test_${unit} test_${unit}.cpp)
  target_link_libraries(test_${unit} PRIVATE marsatt_catch_main Catch2::Catch2 ${ARGN})
  catch_discover_tests(test_${unit} PROPERTIES ${marsatt_sanitized_env})
endfunction()
# (the core's own tests link the core alone: a core header's change rebuilds no dual run for them)
foreach(unit kinematics frames dynamics control cvode euler_poinsot erk splitting)
  marsatt_test_program(${unit} marsatt_core)
endforeach()
foreach(unit sensitivity batch)
  marsatt_test_program(${unit} marsatt)
endforeach()
# test_erk holds the generated tables against ARKODE's own
target_link_libraries(test_erk PRIVATE SUNDIALS::arkode_static SUNDIALS::nvecserial_static)
foreach(unit app scenario sinks sweep sweep_output)
  marsatt_test_program(${unit} marsatt_studies marsatt_cli_parts)
endforeach()

# The house: fronts -> studies -> core, nothing back, drawn from the includes (no build needed).
add_test(NAME house COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/house_test.sh ${PROJECT_SOURCE_DIR})

# End-to-end tests of the command line (bash, against the built binary).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:marsatt_cli>
         ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Outputs never on an input or on each other; replaced ones keep their mode and hard links.
add_test(NAME cli_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/outputs_test.sh $<TARGET_FILE:marsatt_cli>)

# End-to-end tests of `marsatt sweep` (threads, MPI ranks when built with MPI, bad specs).
if(TARGET marsatt_mpi)
  set(marsatt_sweep_mpi $<TARGET_FILE:marsatt_mpi>)
else()
  set(marsatt_sweep_mpi OFF)
endif()
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:marsatt_cli>
         ${CMAKE_CURRENT_SOURCE_DIR}/data ${marsatt_sweep_mpi})
# The batch engine against the scalar one, by cmp (every lane count, thread count, 2 MPI ranks).
add_test(NAME cli_sweep_engines COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_engines_test.sh $<TARGET_FILE:marsatt_cli>
         ${marsatt_sweep_mpi})
# No baseline function compiled for the kernels' wider targets (x86-64: objdump from binutils).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(marsatt_linked $<TARGET_FILE:marsatt_cli> $<TARGET_FILE:test_batch>)
  if(TARGET marsatt_python)
    list(APPEND marsatt_linked $<TARGET_FILE:marsatt_python>)
  endif()
  add_test(NAME batch_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/batch_symbols.sh ${marsatt_linked})
endif()
# End-to-end tests of `marsatt sensitivity` and `marsatt sweep --lincov`.
add_test(NAME cli_sensitivity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sensitivity_test.sh $<TARGET_FILE:marsatt_cli>)
# AddressSanitizer reserves terabytes of address space: the test's ulimit -v check skips there.

# End-to-end tests of `marsatt validate` (verdicts, bad input).
foreach(part verdicts variants files)
  add_test(NAME cli_validate_${part} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_test.sh $<TARGET_FILE:marsatt_cli> ${part})
endforeach()
# ... and on independent solutions (Python with NumPy, the interpreter the top level chose: see
# MARSATT_PYTHON_NUMPY), made once per suite run by a fixture; both skip (77) without NumPy.
set(marsatt_independent ${CMAKE_CURRENT_BINARY_DIR}/independent)
add_test(NAME independent_solutions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/independent/make_solutions.sh
         ${marsatt_independent} ${MARSATT_PYTHON_NUMPY})
set_tests_properties(independent_solutions PROPERTIES FIXTURES_SETUP independent SKIP_RETURN_CODE 77)
# in three parts, so that each runs on its own core and a mutation's killer runs only its part
foreach(part slips combos formats)
  add_test(NAME cli_validate_independent_${part} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_independent_test.sh
           $<TARGET_FILE:marsatt_cli> ${marsatt_independent} ${part})
  set_tests_properties(cli_validate_independent_${part} PROPERTIES FIXTURES_REQUIRED independent SKIP_RETURN_CODE 77)
endforeach()

# ... and the sweep and validate tests take a subset that runs each code path once.
if(MARSATT_SANITIZE OR MARSATT_FUZZ)
  set_tests_properties(cli_sweep cli_sweep_engines cli_validate_variants cli_validate_independent_slips
                       cli_validate_independent_combos PROPERTIES ENVIRONMENT "MARSATT_SANITIZED=1")
endif()

# The longest tests first (CTest starts the dearest first when it has no timings of its own yet,
# as on a clean clone): the short ones then fill the other cores instead of waiting behind them.
set_tests_properties(cli_validate_variants cli_validate_verdicts cli_validate_independent_slips
                     cli_validate_independent_combos cli_validate_independent_formats cli cli_sweep
                     cli_sweep_engines cli_sensitivity PROPERTIES COST 1000)
set_tests_properties(independent_solutions PROPERTIES COST 2000)
