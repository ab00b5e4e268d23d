#pragma once
// The common face of the SUNDIALS-backed integrators (cvode, arkode): the solver and its
// stepping loop live behind a private driver, so SUNDIALS headers stay in lib/src.
#include <memory>

#include "marsatt/integrator.hpp"

namespace marsatt {

class SundialsIntegrator : public Integrator {
 public:
  ~SundialsIntegrator() override;
  void reset(double t0, const State& x0) override;
  /// Restarts the solver at the next advance only if the value really changes.
  void hold_input(const Vec3& u_B) override;
  void set_law(ContinuousLaw* law) override;
  void advance(double t_end) override;

 protected:
  explicit SundialsIntegrator(const RigidBody& body);
  std::unique_ptr<sundials::Driver> driver_;
};

}  // namespace marsatt
