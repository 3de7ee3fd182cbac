#pragma once

#include <filesystem>
#include <string>

namespace slung {

/// What the file system says about a path given by a user.
struct PathLookup {
  std::filesystem::file_status status;  ///< not_found if it does not exist
  /// Why the system cannot look the name up at all ("File name too long", "Permission
  /// denied"), or "" if it could (whether or not the path exists).
  std::string problem;
};

/// Looks `path` up without throwing: a name the system refuses (a part longer than 255 bytes)
/// is the user's bad input, which callers report naming their key or option, not an internal
/// error from std::filesystem.
PathLookup LookUpPath(const std::string& path);

}  // namespace slung
