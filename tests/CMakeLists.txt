find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(marsatt_catch_main OBJECT test_main.cpp)
target_link_libraries(marsatt_catch_main PRIVATE Catch2::Catch2)
# GCC 12 with the sanitizers warns about std::regex inside Catch2's own main (a known false
# positive of -Wmaybe-uninitialized in libstdc++), not about our code.
# -O0: the runner's own code (Catch2's main, its reporters and command line) was the suite's costliest
# compile at -O3 (32 s of CPU, scripts/build-times; 12 s at -O1, 9 s at -O0).
set_source_files_properties(test_main.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-O0")
# Under the sanitizers (10 to 30 times slower) a test may run its slowest numerics at a smaller size
# (MARSATT_SANITIZED, read by the test, which says what it keeps); the plain build runs them whole.
set(marsatt_sanitized_env "")
if(MARSATT_SANITIZE OR MARSATT_FUZZ)
  set(marsatt_sanitized_env ENVIRONMENT MARSATT_SANITIZED=1)
endif()
# The test programs, all on one compiled main, in one of two layouts:
# - MARSATT_UNITY (the default): one program per library it checks (test_core, test_upper,
#   test_studies), its files compiled in unity batches: Catch2's, Eigen's and marsatt's headers are
#   parsed once per batch, not once per file (a clean build's CPU time, docs/reliability.md);
# - MARSATT_UNITY=OFF (scripts/mutants' scratch trees): one program per test file, so that a
#   mutation rebuilds only the program of the test that kills it, and a core header's only the core.
# The test cases are the same in both: CTest names them by their Catch2 names.
function(marsatt_test_program name)
  cmake_parse_arguments(arg "" "" "FILES;LIBS" ${ARGN})
  add_executable(${name})
  foreach(unit ${arg_FILES})
    target_sources(${name} PRIVATE test_${unit}.cpp)
  endforeach()
  target_link_libraries(${name} PRIVATE marsatt_catch_main Catch2::Catch2 ${arg_LIBS})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${MARSATT_UNITY})
  # A Release build compiles the tests' own code at -O1: 1-2 s less per file than -O3
  # (scripts/build-times). The library they check keeps the build type's flags; their own arithmetic,
  # and a header template they instantiate themselves, is IEEE at every level (no -ffast-math, no
  # contraction on x86-64's baseline): the same numbers, only slower code (the suite's C++ tests
  # took 12.4 s at -O3 and 13.6 s at -O1, one at a time).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  catch_discover_tests(${name} PROPERTIES ${marsatt_sanitized_env})
endfunction()
# the core's own tests link the core alone: a core header's change rebuilds no dual run for them;
# test_erk holds the generated tables against ARKODE's own
set(marsatt_core_tests kinematics frames dynamics control cvode euler_poinsot erk splitting)
set(marsatt_core_libs marsatt_core SUNDIALS::arkode_static SUNDIALS::nvecserial_static)
set(marsatt_upper_tests sensitivity batch)
set(marsatt_studies_tests app scenario sinks sweep sweep_output)
set(marsatt_studies_libs marsatt_studies marsatt_cli_parts)
if(MARSATT_UNITY)
  marsatt_test_program(test_core FILES ${marsatt_core_tests} LIBS ${marsatt_core_libs})
  marsatt_test_program(test_upper FILES ${marsatt_upper_tests} LIBS marsatt)
  marsatt_test_program(test_studies FILES ${marsatt_studies_tests} LIBS ${marsatt_studies_libs})
  set(marsatt_batch_test test_upper)
else()
  foreach(unit ${marsatt_core_tests})
    marsatt_test_program(test_${unit} FILES ${unit} LIBS ${marsatt_core_libs})
  endforeach()
  foreach(unit ${marsatt_upper_tests})
    marsatt_test_program(test_${unit} FILES ${unit} LIBS marsatt)
  endforeach()
  foreach(unit ${marsatt_studies_tests})
    marsatt_test_program(test_${unit} FILES ${unit} LIBS ${marsatt_studies_libs})
  endforeach()
  set(marsatt_batch_test test_batch)
endif()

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
  set(marsatt_linked $<TARGET_FILE:marsatt_cli> $<TARGET_FILE:${marsatt_batch_test}>)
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
# MARSATT_PYTHON_NUMPY), made by a fixture (again only where their makers, the interpreter or a
# file made changed: tests/independent/make_solutions.sh); both skip (77) without NumPy.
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
# validate's local defects (issue 40): where and in what each independent solution departs from
# the course's step from its own states, and the definitions against an independent one-step
add_test(NAME cli_validate_defects COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/defects_test.sh $<TARGET_FILE:marsatt_cli>
         ${marsatt_independent} ${MARSATT_PYTHON_NUMPY})
set_tests_properties(cli_validate_defects PROPERTIES FIXTURES_REQUIRED independent SKIP_RETURN_CODE 77)

# validate on a class (issue 41.5): a folder of independent solutions and bad files, each row what
# validate gives the file alone (the plain build only: its 36 validations would take some 10
# minutes under the sanitizers, where cli_validate_defects and the others run each path already)
if(NOT MARSATT_SANITIZE AND NOT MARSATT_FUZZ)
  add_test(NAME cli_validate_class COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validate_class_test.sh $<TARGET_FILE:marsatt_cli>
           ${marsatt_independent})
  set_tests_properties(cli_validate_class PROPERTIES FIXTURES_REQUIRED independent SKIP_RETURN_CODE 77)
endif()

# `marsatt check` (issue 41): answers made independently (tests/independent/check_answers.py, NumPy),
# right at 3 to 17 digits and with each slip, held to docs/check.md; and the files people write, bad
# input, the template and a class of files
# (the plain build only: under the sanitizers a Task 8-11 rerun costs some 70 times as much, and
# the two would take more than the sanitized suite's whole share of CI)
if(NOT MARSATT_SANITIZE AND NOT MARSATT_FUZZ)
  add_test(NAME cli_check_independent COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_test.sh $<TARGET_FILE:marsatt_cli>
           ${MARSATT_PYTHON_NUMPY} independent)
  set_tests_properties(cli_check_independent PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME cli_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_test.sh $<TARGET_FILE:marsatt_cli>
           ${MARSATT_PYTHON_NUMPY} cli)
endif()

# ... and the sweep and validate tests take a subset that runs each code path once.
if(MARSATT_SANITIZE OR MARSATT_FUZZ)
  set_tests_properties(cli_sweep cli_sweep_engines cli_validate_variants cli_validate_verdicts cli_validate_independent_slips
                       cli_validate_independent_combos cli_validate_defects PROPERTIES ENVIRONMENT "MARSATT_SANITIZED=1")
endif()

# The longest tests first (CTest starts the dearest first when it has no timings of its own yet,
# as on a clean clone): the short ones then fill the other cores instead of waiting behind them.
set_tests_properties(cli_validate_variants cli_validate_verdicts cli_validate_independent_slips
                     cli_validate_independent_combos cli_validate_independent_formats cli cli_sweep
                     cli_sweep_engines cli_sensitivity cli_validate_defects PROPERTIES COST 1000)
set_tests_properties(independent_solutions PROPERTIES COST 2000)

# The shell tests' python3 is the interpreter chosen above (tests/lib.sh), not the first in PATH:
# a version manager's shim there (pyenv's) costs 0.2 s a call against 0.03 s, and the shell tests
# make hundreds of calls (docs/reliability.md: the suite 132 -> 93 s on a machine with pyenv).
if(Python3_EXECUTABLE)
  get_property(marsatt_all_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${marsatt_all_tests} APPEND PROPERTY ENVIRONMENT "MARSATT_TEST_PYTHON=${Python3_EXECUTABLE}")
endif()
