add_library(marsatt
  src/kinematics.cpp
  src/orbit.cpp
  src/reference.cpp
  src/tracking.cpp
  src/dynamics.cpp
  src/rk4.cpp
  src/control.cpp
  src/mission.cpp
  src/simulation.cpp
  src/cvode.cpp
  src/integrators.cpp
  src/euler_poinsot.cpp
)
target_include_directories(marsatt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(marsatt PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
# Only the CVODE adapter sees SUNDIALS; the rest of the library is plain C++ and Eigen.
target_link_libraries(marsatt PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial)
