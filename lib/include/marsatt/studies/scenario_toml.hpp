#pragma once
// The scenario loader at the TOML level, for files that hold a scenario and more (sweep specs).
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "marsatt/studies/scenario.hpp"

namespace marsatt::studies {

/// Parses TOML text; a syntax error is an InputError "name:line: what".
toml::table parse_toml(const std::string& text, const std::string& name);
/// The whole file; InputError "path: cannot read the <what>" when it cannot.
/// A TOML integer or float as a finite double; InputError "at: expected a number" otherwise.
/// The one number reader of scenarios and sweep specs.
double read_number(const toml::node& n, const std::string& at);
std::string read_text_file(const std::string& path, const char* what);
/// A scenario from a parsed table (every key checked as parse_scenario checks it), skipping
/// one section that belongs to another reader (a sweep spec's [sweep]).
Scenario scenario_from_table(const toml::table& root, const std::string& name, const std::string& skip_section = "");
/// Sets "section.key" from a TOML value, checked as the loader checks it; the value's line is
/// remembered for messages. check_scenario() then checks the whole.
void set_scenario_key(Scenario& s, const std::string& dotted, const toml::node& value);
void check_scenario(const Scenario& s);
/// Unsets an optional key (control.K, integrator.method, ...); InputError for any other.
void unset_scenario_key(Scenario& s, const std::string& dotted);
/// "name:line: key" for a value read from a file (no line: "name: key"; no name: "key").
std::string where(const std::string& name, const toml::node& n, const std::string& key);
/// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
/// Every scenario key as "section.key", in the file's order.
std::vector<std::string> scenario_keys();

}  // namespace marsatt::studies
