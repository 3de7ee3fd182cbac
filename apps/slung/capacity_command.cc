// `slung capacity SCENARIO.yaml [--out DIR]`: the largest payload mass each controller still
// carries through the scenario, by bisection (campaigns/payload_capacity.h, docs/capacity.md).
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "campaigns/payload_capacity.h"
#include "common/atomic_file.h"
#include "common/staged_output.h"
#include "common/version.h"
#include "config/scenario.h"
#include "config/scenario_overlay.h"
#include "reports/capacity_report.h"

namespace slung::cli {

CommandRunner AddCapacityCommand(CLI::App& app, CommandParts parts) {
  struct Options {
    std::string scenario;
    std::string out = "out/capacity";
    std::vector<std::string> controllers = {"var_param", "smc"};
    double min = 0.05;
    double max = std::numeric_limits<double>::quiet_NaN();
    double tolerance = 0.01;
    int check_points = 3;
    double max_error_growth = 1.0;
    double max_snatch_load = std::numeric_limits<double>::infinity();
    double final_error = 0.1;
    int jobs = 0;
    bool quiet = false;
    std::vector<std::string> sets;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "capacity",
      "Find, for each controller, the largest payload mass that still completes the scenario "
      "(no simulation error such as a slack cable, position error bounded, final error small, "
      "finite mass estimate), by bisection on payload.mass. The scenario needs a rotors: "
      "section (the thrust limit f_max). Writes DIR/capacity.json and DIR/capacity.md and "
      "prints the capacity with the thrust-to-weight ratio 4 f_max/((m_q + m_p) g) it assumes.");
  if (parts == CommandParts::kSummary) return nullptr;
  cmd->add_option("scenario", options->scenario,
                  "Scenario YAML file with a rotors: section (see examples/capacity/)")
      ->required();
  cmd->add_option("--out,-o", options->out, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--controllers", options->controllers,
                  "Comma-separated controllers: var_param, smc")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--min", options->min, "Lightest payload mass of the bracket, kg (> 0)")
      ->check(NotEmpty())
      ->capture_default_str();
  cmd->add_option("--max", options->max,
                  "Heaviest payload mass of the bracket, kg (default: the static hover bound "
                  "4 f_max/g - m_q)")
      ->check(NotEmpty());
  cmd->add_option("--tolerance", options->tolerance, "Bisection tolerance, kg")
      ->check(NotEmpty())
      ->capture_default_str();
  cmd->add_option("--check-points", options->check_points,
                  "Extra flights below the capacity that check monotonicity in mass")
      ->capture_default_str();
  cmd->add_option("--max-error-growth", options->max_error_growth,
                  "A flight fails if max |e_p| exceeds |e_p(0)| + this, m")
      ->check(NotEmpty())
      ->capture_default_str();
  cmd->add_option("--final-error", options->final_error,
                  "A flight fails if the final |e_p| exceeds this, m")
      ->check(NotEmpty())
      ->capture_default_str();
  cmd->add_option("--max-snatch-load", options->max_snatch_load,
                  "A flight fails if the peak cable tension (the snatch load) exceeds this, N "
                  "(default: no limit)");
  cmd->add_option("--jobs,-j", options->jobs,
                  "Controllers searched in parallel (0: one per core); results do not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", options->quiet, "Print only the summary table");
  AddSetOption(cmd, &options->sets);
  cmd->footer(
      "Example:\n  slung capacity examples/capacity/paper-p2p-rotors.yaml --out out/capacity");
  return [options]() {
    const Scenario scenario = LoadScenarioWithSets(options->scenario, options->sets);
    if (!scenario.rotors.enabled) {
      throw BadInput{options->scenario +
                     ": capacity needs rotors.max_thrust (a thrust limit per rotor, N): add a "
                     "rotors: section, e.g. rotors: {max_thrust: 6}"};
    }
    CapacityOptions capacity;
    capacity.controllers = options->controllers;
    capacity.mass_min = options->min;
    capacity.mass_max = options->max;
    capacity.tolerance = options->tolerance;
    capacity.check_points = options->check_points;
    capacity.criteria.max_error_growth = options->max_error_growth;
    capacity.criteria.max_final_error = options->final_error;
    capacity.criteria.max_peak_tension = options->max_snatch_load;
    capacity.jobs = options->jobs;
    if (!options->quiet) {
      capacity.progress = [](const std::string& message) {
        std::printf("%s\n", message.c_str());
        std::fflush(stdout);
      };
    }
    // Validate every option before creating or writing anything.
    try {
      ResolveCapacityOptions(scenario, capacity);
    } catch (const std::invalid_argument& e) {
      throw BadInput{options->scenario + ": " + e.what()};
    }
    StagedOutput output(options->out);  // all-or-nothing (docs/outputs.md)
    const CapacityResult result = FindPayloadCapacity(scenario, capacity);
    nlohmann::json json = CapacityToJson(result);
    json["slung"] = SlungBuildJson();
    if (!options->sets.empty()) json["set"] = options->sets;
    WriteJson(output.Staged("capacity.json"), json);
    WriteFileAtomically(
        output.Staged("capacity.md"),
        CapacityMarkdown(result, options->scenario) + "\nWritten by " + SlungVersionLine() + ".\n");
    output.Commit();
    std::printf("%s", CapacityTable(result).c_str());
    if (!options->quiet) {
      std::printf("wrote %s and %s\n", JoinPath(options->out, "capacity.json").c_str(),
                  JoinPath(options->out, "capacity.md").c_str());
    }
    return kOk;
  };
}

}  // namespace slung::cli
