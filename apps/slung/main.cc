// slung: simulate, control and design controllers for a quadrotor with a slung payload.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "common/atomic_file.h"
#include "config/config_error.h"
#include "systems/simulation/simulation_error.h"

int main(int argc, char** argv) {
  using namespace slung::cli;
  CLI::App app{
      "slung: a quadrotor carrying a cable-suspended payload of unknown mass through wind.\n"
      "Exit codes: 0 success, 1 internal error, 2 bad input (command line, configuration file, "
      "output directory), 3 numerical failure in a simulation, 4 stability verification "
      "failed.",
      "slung"};
  app.require_subcommand(1);
  std::map<CLI::App*, CommandRunner> commands;
  auto add = [&](CommandRunner runner) { commands[app.get_subcommands({}).back()] = runner; };
  add(AddSimulateCommand(app));
  add(AddReproduceCommand(app));
  add(AddVerifyCommand(app));
  add(AddDesignCommand(app));
  add(AddSweepCommand(app));
  add(AddCapacityCommand(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    for (auto& [cmd, run] : commands) {
      if (cmd->parsed()) return run();
    }
    return kInternalError;
  } catch (const BadInput& e) {
    std::fprintf(stderr, "slung: error: %s\n", e.message.c_str());
    return kBadInput;
  } catch (const slung::ConfigError& e) {
    std::fprintf(stderr, "slung: error: %s\n", e.what());
    return kBadInput;
  } catch (const slung::SimulationError& e) {
    std::fprintf(stderr, "slung: numerical failure: %s\n", e.what());
    return kNumericalFailure;
  } catch (const slung::FileError& e) {
    std::fprintf(stderr, "slung: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slung: internal error: %s\n", e.what());
    return kInternalError;
  }
}
