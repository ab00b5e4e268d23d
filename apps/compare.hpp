#pragma once
// marsatt compare: two integrators on one scenario, side by side.
#include <string>

#include "scenario.hpp"

namespace marsatt::app {

/// The scenario's integrator settings for "KIND[:METHOD]" (rk4, erk:fehlberg8, cvode:bdf),
/// validated; option names the command-line option for messages. Throws InputError.
IntegratorConfig integrator_spec(Scenario scenario, const std::string& spec, const std::string& option);

/// Runs both on the scenario, prints the table, writes the difference CSV when csv_path is set.
int run_compare(const Scenario& scenario, const IntegratorConfig& first, const IntegratorConfig& second,
                const std::string& label, const std::string& csv_path);

}  // namespace marsatt::app
