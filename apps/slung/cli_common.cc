#include "apps/slung/cli_common.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/path_lookup.h"

namespace slung::cli {

void PrepareOutputDirectory(const std::string& directory) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw BadInput{"cannot create output directory '" + directory + "': " + ec.message()};
  if (!fs::is_directory(directory)) {
    throw BadInput{"output path '" + directory + "' exists and is not a directory"};
  }
  const fs::path probe = fs::path(directory) / ".slung-write-probe";
  {
    std::ofstream out(probe);
    if (!out) {
      throw BadInput{"output directory '" + directory +
                     "' is not writable: " + std::strerror(errno)};
    }
  }
  fs::remove(probe, ec);
}

bool IsExistingDirectory(const std::string& option, const std::string& path) {
  const PathLookup found = LookUpPath(path);
  if (!found.problem.empty()) throw BadInput{option + " '" + path + "': " + found.problem};
  return std::filesystem::is_directory(found.status);
}

void AddSetOption(CLI::App* cmd, std::vector<std::string>* sets) {
  cmd->add_option("--set", *sets,
                  "Set a scenario key over the file, e.g. --set payload.mass=1.2 or --set "
                  "'wind.turbulence.sigma=[1, 1, 0.5]'. Repeatable; any key of "
                  "docs/scenarios.md, checked like the file")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

const CLI::Validator& NotEmpty() {
  static const CLI::Validator validator(
      [](const std::string& value) {
        return value.empty() ? std::string("expected a number, got an empty value") : "";
      },
      "", "NotEmpty");
  return validator;
}

std::string JoinPath(const std::string& directory, const std::string& file) {
  return (std::filesystem::path(directory) / file).string();
}

bool LaunchedByMpiLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

}  // namespace slung::cli
