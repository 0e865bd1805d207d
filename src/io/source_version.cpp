#include "io/source_version.hpp"

#include "source_version_generated.hpp"  // build/generated: SHZ_SOURCE_VERSION (cmake/source_version.cmake)

namespace shz::io {

const char* source_version() { return SHZ_SOURCE_VERSION; }

}  // namespace shz::io
