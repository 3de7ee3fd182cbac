#include "common/path_lookup.h"

#include <system_error>

namespace slung {

PathLookup LookUpPath(const std::string& path) {
  std::error_code error;
  PathLookup found;
  found.status = std::filesystem::status(path, error);
  if (error && found.status.type() != std::filesystem::file_type::not_found) {
    found.problem = error.message();
  }
  return found;
}

}  // namespace slung
