// slung: simulate, control and design controllers for a quadrotor with a slung payload.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "apps/slung/full_process.h"
#include "common/atomic_file.h"
#include "common/staged_output.h"
#include "common/temporary_registry.h"
#include "common/version.h"
#include "config/config_error.h"
#include "config/config_reader.h"
#include "systems/simulation/simulation_error.h"

namespace {

bool IsCommand(const CLI::App& app, const std::string& word) {
  for (const CLI::App* cmd : app.get_subcommands({})) {
    if (cmd->get_name() == word) return true;
  }
  return false;
}

// "unknown command 'simulat'; did you mean 'simulate'?", with the list of commands.
void ReportUnknownCommand(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* cmd : app.get_subcommands({})) names.push_back(cmd->get_name());
  const std::string nearest = slung::NearestMatch(word, names);
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  std::fprintf(stderr, "slung: error: unknown command '%s'%s (commands: %s; slung --help)\n",
               word.c_str(), nearest.empty() ? "" : ("; did you mean '" + nearest + "'?").c_str(),
               list.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace slung::cli;
  HandOffToFullProcess(argc, argv);
  CLI::App app{
      "slung: a quadrotor carrying a cable-suspended payload of unknown mass through wind.\n"
      "Exit codes: 0 success, 1 internal error, 2 bad input (command line, configuration file, "
      "output directory), 3 numerical failure in a simulation, 4 `verify`: some payload mass "
      "is not certified stable, or `design`: no feasible schedule found.",
      "slung"};
  // Staged outputs and temporaries are removed if SIGINT/SIGTERM/SIGHUP ends the run.
  slung::InstallTemporaryCleanup();
  app.require_subcommand(1);
  app.set_version_flag("--version", slung::SlungVersionLine(), "Print the version and exit");
  app.footer("Example:\n  slung simulate examples/scenarios/paper-helix-1kg.yaml --out out/helix");
  // Only a command named on the command line gets its options (CommandParts).
  auto parts = [&](const char* name) {
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], name) == 0) return CommandParts::kFull;
    }
    return CommandParts::kSummary;
  };
  std::map<CLI::App*, CommandRunner> commands;
  auto add = [&](CommandRunner runner) { commands[app.get_subcommands({}).back()] = runner; };
  add(AddSimulateCommand(app, parts("simulate")));
  add(AddReproduceCommand(app, parts("reproduce")));
  add(AddVerifyCommand(app, parts("verify")));
  add(AddDesignCommand(app, parts("design")));
  add(AddSweepCommand(app, parts("sweep")));
  add(AddCapacityCommand(app, parts("capacity")));
  if (argc > 1 && argv[1][0] != '-' && !IsCommand(app, argv[1])) {
    ReportUnknownCommand(app, argv[1]);
    return kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    for (auto& [cmd, run] : commands) {
      if (cmd->parsed() && run) return run();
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
    std::fprintf(stderr, "slung: error: %s\n", slung::WithFinalPaths(e.what()).c_str());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slung: internal error: %s\n", slung::WithFinalPaths(e.what()).c_str());
    return kInternalError;
  }
}
