#include "marsatt/studies/version.hpp"

namespace marsatt::studies {

const char* version() { return MARSATT_VERSION; }

}  // namespace marsatt::studies
