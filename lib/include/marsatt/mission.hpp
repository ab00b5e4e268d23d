#pragma once
// The mission geometry and its pointing modes.
#include <optional>
#include <string>
#include <string_view>

#include "marsatt/reference.hpp"

namespace marsatt {

enum class Mode { sun, nadir, gmo };
std::string_view mode_name(Mode m);
std::optional<Mode> mode_from_name(std::string_view name);

struct ModeRules {
  double gmo_cone_deg = 35.0;  ///< GMO pointing when angle(r_LMO, r_GMO) < this, (0, 180)
  void validate() const;
};

struct MissionGeometry {
  CircularOrbit lmo;
  CircularOrbit gmo;
  RateMethod gmo_rate = RateMethod::closed_form;
  double gmo_rate_h_s = 1e-3;  ///< finite-difference step when gmo_rate is not closed_form
  bool gmo_dr_reversed = false;  ///< the report's dr = r_LMO - r_GMO (a slip; see gmo_dcm_RN)
  TildeReading gmo_rate_reading = TildeReading::antisymmetric;  ///< of the finite-difference [omega~]
  /// A slip: the GMO frame's N-frame rate mapped into B with [B Rc] as if it held Rc components,
  /// omega_BR_B = omega_BN_B - [BN][RcN]^T N_omega_Rc/N (done by returning [RcN]^T N_omega).
  bool gmo_rate_mapped_with_BR = false;

  /// Both orbits at one instant.
  struct At {
    double t;
    OrbitState lmo;
    OrbitState gmo;
  };
  At at(double t_s) const { return {t_s, orbit_state(lmo, t_s), orbit_state(gmo, t_s)}; }

  /// The reference frame of a mode at an instant.
  Reference reference(Mode mode, const At& g) const;
};

/// The mode rules, ready to evaluate (cos of the cone computed once).
class ModeSelector {
 public:
  explicit ModeSelector(const ModeRules& rules);  ///< validates the rules
  /// sunlit (r_LMO . n2 > 0) -> sun; else inside the GMO cone -> gmo; else nadir.
  Mode select(const MissionGeometry::At& g) const;
  /// The two signed switching functions: g0 = r_LMO . n2 / |r_LMO| (sunlit when > 0) and
  /// g1 = cos(angle(r_LMO, r_GMO)) - cos(cone) (inside the cone when > 0).
  void switching_functions(const MissionGeometry::At& g, double* out) const;

 private:
  double cos_cone_;
};

}  // namespace marsatt
