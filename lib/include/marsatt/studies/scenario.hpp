#pragma once
// Scenario files: the TOML-level description of a run, its loader and its commented dump.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "marsatt/integrators.hpp"
#include "marsatt/simulation.hpp"

namespace marsatt::studies {

/// A bad scenario or option: the message is one line that names the key (and line, if known).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OrbitSpec {
  double radius_km;
  double rate_rad_s;
  double raan_deg;
  double inclination_deg;
  double theta0_deg;
};

/// Every parameter of a run, in the units of the file (degrees where the key says so).
/// The defaults are the capstone mission.
struct Scenario {
  double planet_radius_km = 3396.19;
  double planet_mu_km3_s2 = 42828.3;
  std::string orbit_rates = "stated";  // stated | from_mu | from_mu_lmo | from_mu_gmo (sqrt(mu / r^3): slips)
  OrbitSpec lmo{3796.19, 0.000884797, 20.0, 30.0, 60.0};
  OrbitSpec gmo{20424.2, 0.0000709003, 0.0, 0.0, 250.0};

  Mat3 inertia_kg_m2 = capstone_inertia();
  Vec3 sigma_BN0 = Vec3(0.3, -0.4, 0.5);
  Vec3 omega_BN_B0_deg_s = Vec3(1.0, 1.75, -2.2);

  std::string law = "pd";         // pd | none | constant
  std::string timing = "sampled"; // sampled | continuous | stagewise
  std::string stage_mode = "step";  // stagewise: the mode held over each step | decided at each stage (a slip)
  std::string mode = "auto";      // auto | sun | nadir | gmo
  double control_period_s = 1.0;
  Vec3 torque_Nm = Vec3::Zero();
  double max_decay_time_s = 120.0;
  double max_damping = 1.0;
  std::optional<double> K;
  std::optional<double> P;
  double gmo_cone_deg = 35.0;
  std::string gmo_rate = "closed_form";  // closed_form | forward | central | backward
  std::string gmo_dr = "gmo_minus_lmo";  // gmo_minus_lmo | lmo_minus_gmo (the report's sign)
  double gmo_rate_h_s = 1e-3;
  std::string gmo_rate_reading = "antisymmetric";  // antisymmetric | vee | upper | lower (the FD [omega~])
  std::string gmo_rate_map = "BN";                 // BN | BRc (a slip: N components mapped as Rc ones)
  std::string sigma_BR = "dcm";                    // dcm | subtraction (a slip: the unguarded formula)
  double segment_handoff_s = 0.0;                  // > 0: each mode segment starts from that much earlier (a slip)
  double reference_offset_steps = 0.0;             // the reference frames of this many control steps ahead (a slip)
  std::optional<double> gain_decimals;             // K and P rounded to this many decimals (a slip)

  double final_time_s = 6500.0;
  double output_interval_s = 1.0;

  std::string integrator = "rk4";  // rk4 | erk | cvode | arkode | splitting
  double dt_s = 1.0;
  bool switch_mrp = true;
  bool switch_mrp_in_stages = false;  // rk4: the switch applied to the stage states too (a slip)
  /// adams | bdf (cvode), dopri5 | verner6 | fehlberg8 (erk, arkode), lp2 | lp4 | exact
  /// (splitting); unset: the integrator's default (adams, verner6, dopri5, lp2); rk4 has none.
  std::optional<std::string> method;
  std::string axis_order = "min-max-mid";  // splitting
  double rtol = 1e-10;
  std::optional<double> atol_sigma;
  std::optional<double> atol_omega_rad_s;
  long long max_steps = 100000;
  long long max_total_steps = 10000000;
  long long max_order = 0;
  double max_step_s = 0.0;
  bool analytic_jacobian = true;

  /// Where the values came from, for messages (not part of the scenario itself): the file name
  /// and the line of each key the file set ("section.key" -> line).
  std::string source;
  std::map<std::string, long> key_lines;

  /// The library's configuration; throws InputError naming the key (and its line) when a value
  /// is invalid.
  SimulationConfig simulation() const;
  IntegratorConfig integrator_config() const;
  /// "file:line: key: what" when the file set the key, else "key: what".
  InputError error(const std::string& key, const std::string& what) const;
};

/// The scenario's integrator settings for "KIND[:METHOD]" (rk4, erk:fehlberg8, cvode:bdf),
/// validated; option names the command-line option for messages. Throws InputError.
IntegratorConfig integrator_spec(Scenario scenario, const std::string& spec, const std::string& option);

/// Loads a scenario file over the defaults. Throws InputError ("file:line: key: what").
Scenario load_scenario(const std::string& path);
/// Parses scenario text (name is used in messages). Throws InputError.
Scenario parse_scenario(const std::string& text, const std::string& name);
/// The scenario as commented TOML that loads back to the same values.
std::string dump_scenario(const Scenario& s);

}  // namespace marsatt::studies
