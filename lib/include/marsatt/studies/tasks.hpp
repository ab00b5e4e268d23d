#pragma once
// The capstone's Tasks 1-11 as one JSON document and as a table.
#include <nlohmann/json.hpp>
#include <string>

#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

/// Computes every task on the scenario's geometry and spacecraft with the given integrator
/// settings (Tasks 7-11 integrate; Tasks 1-6 are closed form).
nlohmann::ordered_json compute_tasks(const Scenario& scenario);
/// The same document as a readable table.
std::string tasks_table(const nlohmann::ordered_json& tasks);

}  // namespace marsatt::studies
