#include "marsatt/mission.hpp"

#include <cmath>
#include <stdexcept>

#include "marsatt/errors.hpp"

namespace marsatt {

std::string_view mode_name(Mode m) {
  switch (m) {
    case Mode::sun: return "sun";
    case Mode::nadir: return "nadir";
    case Mode::gmo: return "gmo";
  }
  return "?";
}

std::optional<Mode> mode_from_name(std::string_view name) {
  if (name == "sun") return Mode::sun;
  if (name == "nadir") return Mode::nadir;
  if (name == "gmo") return Mode::gmo;
  return std::nullopt;
}

void ModeRules::validate() const {
  if (!(gmo_cone_deg > 0.0 && gmo_cone_deg < 180.0))
    throw InvalidSetting("gmo_cone_deg", "gmo_cone_deg must be in (0, 180)");
}

Reference MissionGeometry::reference(Mode mode, const At& g) const {
  switch (mode) {
    case Mode::sun: return sun_reference();
    case Mode::nadir: return nadir_reference(g.lmo, lmo.rate_rad_s());
    case Mode::gmo: {
      Reference r = gmo_rate == RateMethod::closed_form
                        ? gmo_reference(g.lmo, g.gmo, gmo_dr_reversed)
                        : gmo_reference(lmo, gmo, g.t, gmo_rate, gmo_rate_h_s, gmo_dr_reversed, gmo_rate_reading);
      if (gmo_rate_mapped_with_BR) r.omega_RN_N = r.dcm_RN.transpose() * r.omega_RN_N;
      return r;
    }
  }
  throw std::logic_error("unknown mode");
}

namespace {
double validated_cos_cone(const ModeRules& rules) {
  rules.validate();
  return std::cos(deg_to_rad(rules.gmo_cone_deg));
}
}  // namespace

ModeSelector::ModeSelector(const ModeRules& rules) : cos_cone_(validated_cos_cone(rules)) {}

void ModeSelector::switching_functions(const MissionGeometry::At& g, double* out) const {
  const double r_lmo = g.lmo.r_N.norm();
  out[0] = g.lmo.r_N.y() / r_lmo;
  out[1] = g.lmo.r_N.dot(g.gmo.r_N) / (r_lmo * g.gmo.r_N.norm()) - cos_cone_;
}

Mode ModeSelector::select(const MissionGeometry::At& g) const {
  double f[2];
  switching_functions(g, f);
  if (f[0] > 0.0) return Mode::sun;
  if (f[1] > 0.0) return Mode::gmo;
  return Mode::nadir;
}

}  // namespace marsatt
