#pragma once
#include <string>

#include "scenario.hpp"

namespace marsatt::app {

/// Runs RK4 and CVODE on one scenario and prints them side by side; csv_path (if not empty)
/// gets the difference over time. Returns the exit code.
int run_compare(const Scenario& scenario, const std::string& label, const std::string& csv_path);

}  // namespace marsatt::app
