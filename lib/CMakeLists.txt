add_library(marsatt
  src/kinematics.cpp
  src/orbit.cpp
  src/reference.cpp
  src/tracking.cpp
  src/dynamics.cpp
  src/control.cpp
  src/mission.cpp
  src/simulation.cpp
  src/euler_poinsot.cpp
  src/random.cpp
  # the integrator family: one folder, one factory
  src/integrators/factory.cpp
  src/integrators/rk4.cpp
  src/integrators/erk.cpp
  src/integrators/sundials.cpp
  src/integrators/cvode.cpp
  src/integrators/arkode.cpp
  src/integrators/splitting.cpp
)
target_include_directories(marsatt PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Boost is header-only and used inside src/ only: it stays out of the installed package.
target_link_libraries(marsatt PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:Boost::headers> fmt::fmt)
set_target_properties(marsatt PROPERTIES EXPORT_NAME marsatt)
# Only src/integrators sees SUNDIALS (the adapters and the Butcher tables); the rest of the
# library is plain C++ and Eigen.
target_link_libraries(marsatt PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial)
