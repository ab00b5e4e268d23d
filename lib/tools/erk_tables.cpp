// Writes erk's Butcher tables as a C++ header, from ARKODE (ARKodeButcherTable_LoadERK), run at
// build time: the coefficients are never typed by hand, and a build without SUNDIALS (the
// WebAssembly one) compiles the same numbers. Each double is printed as a hexadecimal float,
// which reads back to the same bits.
//   marsatt_erk_tables OUT.hpp
#include <cstdio>  // before SUNDIALS' header, which uses FILE without it
#include <string>

#include <arkode/arkode_butcher_erk.h>

namespace {

struct Entry {
  const char* name;  // ErkMethod's enumerator
  ARKODE_ERKTableID id;
  const char* arkode_name;
};
// The ARKODE table of each ErkMethod, in the enum's order (marsatt/integrators/erk.hpp).
constexpr Entry kTables[] = {{"dopri5", ARKODE_DORMAND_PRINCE_7_4_5, "ARKODE_DORMAND_PRINCE_7_4_5"},
                             {"verner6", ARKODE_VERNER_8_5_6, "ARKODE_VERNER_8_5_6"},
                             {"fehlberg8", ARKODE_FEHLBERG_13_7_8, "ARKODE_FEHLBERG_13_7_8"}};

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: marsatt_erk_tables OUT.hpp\n");
    return 2;
  }
  std::string o =
      "#pragma once\n// Generated at build time by marsatt_erk_tables from ARKodeButcherTable_LoadERK: do not edit.\n"
      "namespace marsatt::erk_tables {\n\n"
      "struct Table {\n  const char* arkode_name;\n  int stages, q, p;\n  double A[13][13], b[13], c[13];\n};\n\n"
      "// In ErkMethod's order.\ninline constexpr Table kTables[] = {\n";
  for (const Entry& e : kTables) {
    ARKodeButcherTable B = ARKodeButcherTable_LoadERK(e.id);
    if (B == nullptr || B->stages > 13) {
      std::fprintf(stderr, "marsatt_erk_tables: ARKODE has no table %s\n", e.arkode_name);
      return 1;
    }
    o += "    // " + std::string(e.name) + "\n    {\"" + e.arkode_name + "\", " + std::to_string(B->stages) + ", " +
         std::to_string(B->q) + ", " + std::to_string(B->p) + ",\n     {";
    for (int i = 0; i < B->stages; ++i) {
      o += "{";
      for (int j = 0; j < B->stages; ++j) o += hex(B->A[i][j]) + (j + 1 < B->stages ? ", " : "");
      o += i + 1 < B->stages ? "},\n      " : "}";
    }
    o += "},\n     {";
    for (int i = 0; i < B->stages; ++i) o += hex(B->b[i]) + (i + 1 < B->stages ? ", " : "");
    o += "},\n     {";
    for (int i = 0; i < B->stages; ++i) o += hex(B->c[i]) + (i + 1 < B->stages ? ", " : "");
    o += "}},\n";
    ARKodeButcherTable_Free(B);
  }
  o += "};\n\n}  // namespace marsatt::erk_tables\n";
  // Written whole, then renamed: a failed run leaves no half header for the build to take.
  const std::string tmp = std::string(argv[1]) + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr || std::fputs(o.c_str(), f) < 0 || std::fclose(f) != 0 || std::rename(tmp.c_str(), argv[1]) != 0) {
    std::fprintf(stderr, "marsatt_erk_tables: cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
