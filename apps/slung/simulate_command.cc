// `slung simulate SCENARIO.yaml --out DIR`: one flight, written as trajectory.csv and
// summary.json.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "analysis/csv_stream_writer.h"
#include "analysis/flight_figures.h"
#include "analysis/gnuplot.h"
#include "analysis/time_series_csv.h"
#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "closed_loop/flight_log_selection.h"
#include "closed_loop/flight_warnings.h"
#include "closed_loop/scenario_runner.h"
#include "common/atomic_file.h"
#include "common/staged_output.h"
#include "common/version.h"
#include "config/scenario.h"
#include "config/scenario_overlay.h"

namespace slung::cli {

namespace {

// DIR/plots/ (analysis/flight_figures.h); without gnuplot a warning and nothing.
std::vector<std::string> WritePlots(const Scenario& scenario, const FlightResult& result,
                                    const std::string& out) {
  if (!IsGnuplotAvailable()) {
    std::fprintf(stderr, "slung: warning: gnuplot not found (%s): --plots skipped\n",
                 GnuplotExecutable().c_str());
    return {};
  }
  const std::string dir = JoinPath(out, "plots");
  std::filesystem::create_directories(dir);
  MassSteps mass = {{0.0, scenario.vehicle.payload_mass}};
  for (const Scenario::PayloadChange& change : scenario.payload_changes) {
    mass.emplace_back(change.time, change.mass);
  }
  return WriteFlightFigures(result.log, mass, scenario.name, dir);
}

// The flight, with trajectory.csv written into `output` while it flies by a second thread,
// which also keeps the channels the summary reads (FlightLogSelection), so that formatting
// overlaps the integration and the full log is never held. The figures need the whole log:
// with `keep_log` it is kept and the caller writes the file.
FlightResult Fly(const Scenario& scenario, bool keep_log, const StagedOutput& output) {
  if (keep_log) return RunScenario(scenario);
  FlightLogSelection selection(scenario.duration, scenario.log_period);
  std::optional<CsvStreamWriter> csv;  // opened on the first piece, which names the channels
  FlightResult result = RunScenarioStreamed(scenario, [&](TimeSeries piece) {
    if (!csv) {
      csv.emplace(output.Staged("trajectory.csv"), piece.width(), piece.labels(), 10,
                  AtomicWriteOptions{}, [&selection](const TimeSeries& p) { selection.Add(p); });
    }
    csv->Append(std::move(piece));
  });
  // Every flight records t = 0, so the file exists; the check guards that invariant.
  if (!csv) throw std::logic_error("simulate: the flight recorded no sample");
  csv->Commit();
  result.log = selection.Take();
  return result;
}

}  // namespace

CommandRunner AddSimulateCommand(CLI::App& app, CommandParts parts) {
  struct Options {
    std::string scenario;
    std::string out = "out/simulate";
    bool no_timing = false;
    bool quiet = false;
    bool plots = false;
    std::vector<std::string> sets;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Fly one scenario (vehicle, payload, controller, disturbance, trajectory, integrator "
      "settings from a YAML file) and write DIR/trajectory.csv (one row per log sample: t, "
      "vehicle and payload position and velocity, swing angles and rates, attitude, body rates, "
      "commanded and produced thrust, torque, drag on the vehicle, cable tension, mass estimate, "
      "reference, wind, the swing the controller sees) and DIR/summary.json (IAE per channel, "
      "final error, settling time, peak swing, final mass estimate, solver statistics, "
      "warnings, the slung version, the resolved scenario); docs/outputs.md lists every column "
      "and key. A flight that diverges or ends more than 1 m from its reference exits 0 with a "
      "warning on stderr.");
  if (parts == CommandParts::kSummary) return nullptr;
  cmd->add_option("scenario", options->scenario, "Scenario YAML file (see examples/scenarios/)")
      ->required();
  cmd->add_option("--out,-o", options->out, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_flag("--no-timing", options->no_timing,
                "Leave the wall-clock time out of summary.json, so repeated runs give "
                "byte-identical files");
  cmd->add_flag("--quiet,-q", options->quiet, "Print nothing on success");
  AddSetOption(cmd, &options->sets);
  cmd->add_flag("--plots", options->plots,
                "Also render DIR/plots/: position.png (against the reference), swing.png, "
                "forces.png (thrust, tension), mass.png (estimate), path.png (3-D path of vehicle "
                "and payload) and animation.gif (vehicle, cable and payload), with gnuplot");
  cmd->footer("Example:\n  slung simulate examples/scenarios/paper-helix-1kg.yaml --out out/helix");
  return [options]() {
    const Scenario scenario = LoadScenarioWithSets(options->scenario, options->sets);
    // Nothing reaches --out unless every file was written (docs/outputs.md).
    StagedOutput output(options->out);
    const FlightResult result = Fly(scenario, options->plots, output);
    nlohmann::json summary = MakeSummary(scenario, result);
    if (options->no_timing) summary.erase("wall_time");
    summary["slung"] = SlungBuildJson();
    const std::vector<std::string> warnings = FlightWarnings(result.log);
    summary["warnings"] = warnings;
    if (options->plots) WriteCsv(output.Staged("trajectory.csv"), result.log);
    WriteJson(output.Staged("summary.json"), summary);
    std::vector<std::string> figures;
    if (options->plots) figures = WritePlots(scenario, result, output.staging());
    output.Commit();
    const std::string csv = JoinPath(options->out, "trajectory.csv");
    const std::string json = JoinPath(options->out, "summary.json");
    if (!options->quiet) {
      std::printf("%s: %.1f s simulated in %.3f s wall (%lld steps, %lld RHS evaluations)\n",
                  scenario.name.c_str(), result.simulated_time, result.wall_time,
                  static_cast<long long>(result.statistics.steps),
                  static_cast<long long>(result.statistics.rhs_evaluations));
      std::printf("  IAE x %.4f  y %.4f  z %.4f  alpha %.4f  beta %.4f\n",
                  summary["iae"]["x"].get<double>(), summary["iae"]["y"].get<double>(),
                  summary["iae"]["z"].get<double>(), summary["iae"]["alpha"].get<double>(),
                  summary["iae"]["beta"].get<double>());
      std::printf("  final |e_p| %.2e m, final mass estimate %.4f kg (true %.4f kg)\n",
                  summary["final_position_error"]["norm"].get<double>(),
                  summary["final_mass_estimate"].get<double>(), scenario.final_payload_mass());
      std::printf("  wrote %s and %s\n", csv.c_str(), json.c_str());
      if (!figures.empty()) {
        std::printf("  wrote %zu figures in %s\n", figures.size(),
                    JoinPath(options->out, "plots").c_str());
      }
    }
    // Even with --quiet: the flight completed, but its numbers are not a tracking result.
    for (const std::string& w : warnings) {
      std::fprintf(stderr, "slung: warning: %s: %s\n", scenario.name.c_str(), w.c_str());
    }
    return kOk;
  };
}

}  // namespace slung::cli
