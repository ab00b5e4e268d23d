#pragma once
// The time history's CSV (marsatt run --out, the web page's download): its header and rows.
#include <string>

#include "marsatt/simulation.hpp"

namespace marsatt::studies {

/// The time history's CSV header line (with its newline) and one sample's row (the shortest
/// decimal that reads back to each double).
std::string history_csv_header();
void append_history_row(std::string& out, const Sample& s);

}  // namespace marsatt::studies
