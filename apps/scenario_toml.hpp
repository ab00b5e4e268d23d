#pragma once
// The scenario loader at the TOML level, for files that hold a scenario and more (sweep specs).
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "scenario.hpp"

namespace marsatt::app {

/// Parses TOML text; a syntax error is an InputError "name:line: what".
toml::table parse_toml(const std::string& text, const std::string& name);
/// The whole file; InputError "path: cannot read the <what>" when it cannot.
std::string read_text_file(const std::string& path, const char* what);
/// A scenario from a parsed table (every key checked as parse_scenario checks it).
Scenario scenario_from_table(const toml::table& root, const std::string& name);
/// Every scenario key as "section.key", in the file's order.
std::vector<std::string> scenario_keys();

}  // namespace marsatt::app
