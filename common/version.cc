#include "common/version.h"

// Both are set by the top-level CMakeLists.txt on this file alone, so a new commit recompiles
// nothing else.
#ifndef SLUNG_VERSION
#define SLUNG_VERSION "unknown"
#endif
#ifndef SLUNG_SOURCE_COMMIT
#define SLUNG_SOURCE_COMMIT "unknown"
#endif

namespace slung {

const char* SlungVersion() { return SLUNG_VERSION; }

const char* SlungSourceCommit() { return SLUNG_SOURCE_COMMIT; }

nlohmann::json SlungBuildJson() {
  return {{"version", SlungVersion()}, {"commit", SlungSourceCommit()}};
}

std::string SlungVersionLine() {
  return std::string("slung ") + SlungVersion() + " (source " + SlungSourceCommit() + ")";
}

}  // namespace slung
