#pragma once
// The simulation driver: geometry -> reference -> tracking error -> control -> integrator.
#include <functional>
#include <optional>
#include <vector>

#include "marsatt/control.hpp"
#include "marsatt/integrator.hpp"
#include "marsatt/mission.hpp"

namespace marsatt {

enum class ControlLaw {
  pd,        ///< u = -K sigma_BR - P omega_BR (the mission)
  none,      ///< torque-free
  constant,  ///< a constant body torque
};
enum class ControlTiming {
  sampled,     ///< zero-order hold at the control period (the course's semantics)
  continuous,  ///< u evaluated inside the right-hand side
};

struct SimulationConfig {
  MissionGeometry geometry{capstone_lmo(), capstone_gmo()};
  Mat3 inertia_B = capstone_inertia();  ///< kg m^2
  State x0 = capstone_initial_state();  ///< [sigma_BN; omega_BN_B (rad/s)]

  ControlLaw law = ControlLaw::pd;
  Vec3 constant_torque_B = Vec3::Zero();  ///< N m, for ControlLaw::constant
  std::optional<PdGains> gains;           ///< explicit gains; else designed from requirements
  GainRequirements requirements;
  std::optional<Mode> fixed_mode;  ///< point in one mode only; else the mode rules decide
  ModeRules rules;
  ControlTiming timing = ControlTiming::sampled;

  double final_time_s = 6500.0;
  double control_period_s = 1.0;  ///< sampled control: the zero-order-hold period
  double output_interval_s = 1.0; ///< recording cadence (a multiple of the control period when sampled)

  void validate() const;  ///< throws std::invalid_argument naming the bad setting
  PdGains resolved_gains() const;
  GainReport gain_report() const;
};

struct Sample {
  double t = 0.0;
  Mode mode = Mode::sun;
  State x = State::Zero();  ///< [sigma_BN; omega_BN_B]
  Reference ref;            ///< the mode's reference frame R at t: [RN] and N_omega_R/N
  TrackingError error;
  Vec3 u_B = Vec3::Zero();
  Vec3 H_N = Vec3::Zero();
  double T = 0.0;
  double pointing_error_deg = 0.0;  ///< principal angle of sigma_BR
};

struct ModeSwitch {
  double t;
  Mode mode;
};

struct SimulationResult {
  std::vector<Sample> samples;
  std::vector<ModeSwitch> mode_switches;  ///< starts with t = 0
  GainReport gains;
  IntegratorStats stats;
  /// The sample at time t (within 1e-9 s); throws std::out_of_range when not recorded.
  const Sample& at(double t) const;
};

/// Called now and then with the simulated time, for progress reports of long runs.
using ProgressFn = std::function<void(double t_s)>;

/// Runs the configured scenario with the given integrator from t = 0.
SimulationResult simulate(const SimulationConfig& config, Integrator& integrator,
                          const ProgressFn& progress = {});

}  // namespace marsatt
