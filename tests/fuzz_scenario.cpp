// libFuzzer target for the scenario loader: every input either loads or gives a clear
// InputError. Anything else (a crash, another exception, a leak, a hang) is a finding.
// Build and run: scripts/fuzz [SECONDS]
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const marsatt::app::Scenario s = marsatt::app::parse_scenario(text, "fuzz.toml");
    // a loaded scenario must also dump and reload to the same text
    const std::string dumped = marsatt::app::dump_scenario(s);
    if (marsatt::app::dump_scenario(marsatt::app::parse_scenario(dumped, "dump.toml")) != dumped) __builtin_trap();
  } catch (const marsatt::app::InputError& e) {
    if (std::string(e.what()).empty()) __builtin_trap();  // an error must say something
  }
  return 0;
}
