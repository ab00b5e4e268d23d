# The Python module `marsatt` (pybind11). Importable from the build tree with
#   PYTHONPATH=build/python python3 -c "import marsatt"
# and after `cmake --install` from <prefix>/${MARSATT_PYTHON_INSTALL_DIR}.
pybind11_add_module(marsatt_python NO_EXTRAS marsatt_module.cpp)  # no LTO: a faster build, the same speed
set_target_properties(marsatt_python PROPERTIES OUTPUT_NAME marsatt LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(marsatt_python PRIVATE marsatt_studies)
# the bindings at -O1 in a Release build (13 -> 10 s of compile): they convert arguments and
# results; the runs are the library's, compiled with the build type's flags
target_compile_options(marsatt_python PRIVATE $<$<CONFIG:Release>:-O1>)
install(TARGETS marsatt_python LIBRARY DESTINATION ${MARSATT_PYTHON_INSTALL_DIR} COMPONENT python)

if(MARSATT_BUILD_TESTS)
  # skipped (77), with the reason, where that interpreter has no pytest (python3-pytest)
  add_test(NAME python COMMAND bash -c "\"$0\" -c 'import pytest' 2> /dev/null || { echo \"SKIP: $0 has no pytest (apt-get install python3-pytest)\"; exit 77; }; exec \"$0\" -m pytest -q -p no:cacheprovider \"$1\""
           ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MARSATT_CLI=$<TARGET_FILE:marsatt_cli>;MARSATT_DATA=${PROJECT_SOURCE_DIR}/tests/data")
  add_test(NAME python_example COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/accuracy_study.py
           ${CMAKE_CURRENT_BINARY_DIR}/accuracy_study.png)
  set_tests_properties(python_example PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mpl")
endif()
