// toml++'s implementation, compiled once into the studies library: the rest of marsatt includes
// toml++ with TOML_HEADER_ONLY=0, so no program needs the shared libtomlplusplus at start-up.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
