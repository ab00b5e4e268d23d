# The command line. `marsatt_app` holds everything but main(), so tests can reach the loader.
add_library(marsatt_app STATIC scenario.cpp overrides.cpp output.cpp tasks.cpp compare.cpp sweep.cpp cluster.cpp
            validate.cpp)
target_include_directories(marsatt_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(marsatt_app PUBLIC marsatt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus fmt::fmt
                      Threads::Threads)
# `marsatt sweep` spreads its cases over MPI ranks when built with MPI and started by mpirun/srun.
if(MARSATT_WITH_MPI AND MPI_CXX_FOUND)
  target_link_libraries(marsatt_app PUBLIC MPI::MPI_CXX)
  target_compile_definitions(marsatt_app PRIVATE MARSATT_HAVE_MPI)
endif()

add_executable(marsatt_cli main.cpp)
set_target_properties(marsatt_cli PROPERTIES OUTPUT_NAME marsatt)
target_link_libraries(marsatt_cli PRIVATE marsatt_app CLI11::CLI11)
