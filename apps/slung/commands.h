#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace slung::cli {

/// Each command adds its subcommand to `app` and returns the function that runs it (returning
/// an exit code). Commands throw BadInput / ConfigError / SimulationError; main() maps them.
using CommandRunner = std::function<int()>;

CommandRunner AddSimulateCommand(CLI::App& app);
CommandRunner AddReproduceCommand(CLI::App& app);
CommandRunner AddVerifyCommand(CLI::App& app);
CommandRunner AddDesignCommand(CLI::App& app);
CommandRunner AddSweepCommand(CLI::App& app);
CommandRunner AddCapacityCommand(CLI::App& app);

}  // namespace slung::cli
