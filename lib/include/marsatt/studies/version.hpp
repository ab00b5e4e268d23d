#pragma once
// marsatt's version, one source for every front (the project's VERSION in CMakeLists.txt).
namespace marsatt::studies {

/// "0.1.0"
const char* version();

}  // namespace marsatt::studies
