// `slung design DESIGN.yaml --out SCHEDULE.yaml [--jobs N] [--plots DIR]`: searches a gain
// schedule (design/gain_schedule_design.h), writes it, and beside it SCHEDULE.summary.json and
// SCHEDULE.summary.md comparing it with Table 2 (IAE per report case, stability margins).
#include <memory>
#include <string>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "apps/slung/full_process.h"

namespace slung::cli {

CommandRunner AddDesignCommand(CLI::App& app, CommandParts parts) {
  auto options = std::make_shared<DesignCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Search a gain schedule (gains at payload-mass knots) that minimises the weighted IAE of "
      "full nonlinear flights over a mass grid, subject to A2 being Hurwitz with a margin on a "
      "dense mass grid and a thrust limit (Ipopt H2 start, NLopt COBYLA search). Writes the "
      "schedule YAML and, beside it, .summary.json and .summary.md comparing it with Table 2. "
      "Exits 4 if no feasible schedule was found.");
  if (parts == CommandParts::kSummary) return nullptr;
  cmd->add_option("design", options->config, "DESIGN.yaml (see examples/designs/default.yaml)")
      ->required();
  cmd->add_option("--out,-o", options->out, "Schedule YAML to write")->required();
  cmd->add_option("--jobs,-j", options->jobs,
                  "Threads per evaluation (0: all cores); the result does not depend on it")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  CLI::Option* plots_option =
      cmd->add_option("--plots", options->plots,
                      "Directory for gains.png, poles.png, abscissa.png (designed vs Table 2)");
  cmd->add_flag("--quiet,-q", options->quiet, "Print only the result line");
  AddSetOption(cmd, &options->sets);
  cmd->footer(
      "Exit codes: 0 a schedule was written; 4 no feasible schedule was found (no schedule "
      "meets the stability margin and the thrust limit; nothing is written); 2 bad input.\n\n"
      "Example (one to two minutes):\n"
      "  slung design examples/designs/default.yaml --out out/design/designed.yaml --plots "
      "out/design");
  return [options, plots_option]() {
    if (plots_option->count() > 0 && options->plots.empty()) {
      throw BadInput{"--plots: the output path is empty"};
    }
    return RunDesignCommand(*options);
  };
}

}  // namespace slung::cli
