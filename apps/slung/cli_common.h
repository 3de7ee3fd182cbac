#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace slung::cli {

/// Exit codes of the slung command-line tool (documented in the README).
enum ExitCode : int {
  kOk = 0,
  kInternalError = 1,       // a bug or an unexpected system failure
  kBadInput = 2,            // bad command line, configuration file or output directory
  kNumericalFailure = 3,    // the simulation failed (message gives the simulated time)
  kVerificationFailed = 4,  // verify: a mass not certified; design: no feasible schedule
};

/// Raised by commands for bad user input; main() prints it and exits with kBadInput.
struct BadInput {
  std::string message;
};

/// Creates `directory` if needed and checks that files can be created in it; throws BadInput
/// naming the directory otherwise. Writes nothing that stays behind.
void PrepareOutputDirectory(const std::string& directory);

/// Whether `path`, given as `option`, names an existing directory; false if it names nothing
/// or something else. Throws BadInput naming the option when the system cannot look the name up
/// (a part longer than 255 bytes, a loop of links, no permission).
bool IsExistingDirectory(const std::string& option, const std::string& path);

/// Adds `--set KEY=VALUE` (repeatable) to `cmd`: scenario keys set over the scenario file.
void AddSetOption(CLI::App* cmd, std::vector<std::string>* sets);

/// True when an MPI launcher (mpirun, mpiexec; PMI or PMIx) started this process.
bool LaunchedByMpiLauncher();

/// Refuses an empty value (CLI11 would read `--margin ''` as 0); for numeric options.
const CLI::Validator& NotEmpty();

/// Joins a directory and a file name.
std::string JoinPath(const std::string& directory, const std::string& file);

}  // namespace slung::cli
