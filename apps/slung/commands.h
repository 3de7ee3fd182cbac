#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace slung::cli {

/// Each command adds its subcommand to `app` and returns the function that runs it (returning
/// an exit code). Commands throw BadInput / ConfigError / SimulationError; main() maps them.
using CommandRunner = std::function<int()>;

/// What an Add*Command builds: the subcommand's name and description only, which is all
/// `slung --help` shows (the runner returned is empty), or also its options and runner, for
/// the command on the command line, so start-up does not build every command's options and
/// validators (docs/architecture.md).
enum class CommandParts { kSummary, kFull };

CommandRunner AddSimulateCommand(CLI::App& app, CommandParts parts);
CommandRunner AddReproduceCommand(CLI::App& app, CommandParts parts);
CommandRunner AddVerifyCommand(CLI::App& app, CommandParts parts);
CommandRunner AddDesignCommand(CLI::App& app, CommandParts parts);
CommandRunner AddSweepCommand(CLI::App& app, CommandParts parts);
CommandRunner AddCapacityCommand(CLI::App& app, CommandParts parts);

}  // namespace slung::cli
