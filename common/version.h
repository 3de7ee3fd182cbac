#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace slung {

/// The release of slung: the CMake project version, e.g. "0.1.0".
const char* SlungVersion();

/// The source the build was configured from: `git describe --always --dirty` when CMake ran
/// (so a commit made since shows only after the next configure), the cache variable
/// SLUNG_SOURCE_COMMIT if set, or "unknown" outside a git checkout.
const char* SlungSourceCommit();

/// {"version": SlungVersion(), "commit": SlungSourceCommit()}: the "slung" entry of
/// summary.json, certificates and the other JSON outputs.
nlohmann::json SlungBuildJson();

/// "slung 0.1.0 (source 4865029)": what `slung --version` prints and reports show.
std::string SlungVersionLine();

}  // namespace slung
