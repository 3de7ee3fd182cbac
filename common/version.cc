#include "common/version.h"

// SLUNG_VERSION and SLUNG_SOURCE_COMMIT, written by the top-level CMakeLists.txt.
#include "slung_version_info.h"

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
