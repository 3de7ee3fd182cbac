// The work of `slung design` (in slung-full, which links the optimisers): searches a gain
// schedule (design/gain_schedule_optimizer.h), writes it, and beside it SCHEDULE.summary.json
// and SCHEDULE.summary.md comparing it with Table 2 (IAE per report case, stability margins).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "analysis/gnuplot.h"
#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "apps/slung/full_process.h"
#include "common/atomic_file.h"
#include "common/staged_output.h"
#include "common/string_format.h"
#include "common/version.h"
#include "config/design_config.h"
#include "config/gain_schedule_yaml.h"
#include "config/scenario_overlay.h"
#include "design/gain_schedule_optimizer.h"
#include "stability/closed_loop_matrix.h"
#include "stability/eigenvalue_tracking.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung::cli {
namespace {

const char* kChannels[] = {"x", "y", "z", "alpha", "beta"};

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

struct ScheduleReport {
  std::vector<FlightCaseResult> cases;  // the report scenarios as written
  double total_iae = 0.0;               // Σ cases Σ channels (unweighted)
  double max_abscissa = 0.0;            // over the stability grid
  double max_thrust = 0.0;
};

// `disturbance`: the disturbance-adaptive design's rates and leakages flown with `schedule`.
ScheduleReport Report(const GainSchedule& schedule, const DesignConfig& config,
                      const DisturbanceEstimatorParameters& disturbance, int jobs) {
  ScheduleReport r;
  r.max_abscissa = DesignAbscissa(schedule, config, disturbance, config.StabilityMasses());
  if (!config.report_scenarios.empty()) {
    r.cases = FlyCases(schedule, WithDisturbanceGains(config.report_scenarios, disturbance), {},
                       config.log_period, jobs, config.rotor_limits);
  }
  for (const FlightCaseResult& c : r.cases) {
    r.total_iae += c.failed ? std::numeric_limits<double>::quiet_NaN() : c.iae.sum();
    r.max_thrust = std::max(r.max_thrust, c.max_thrust);
  }
  return r;
}

nlohmann::json ReportJson(const ScheduleReport& r, bool rotors) {
  nlohmann::json cases = nlohmann::json::array();
  for (const FlightCaseResult& c : r.cases) {
    nlohmann::json j{{"scenario", c.scenario}, {"payload_mass", c.payload_mass}};
    for (int i = 0; i < 5; ++i) j["iae"][kChannels[i]] = Number(c.iae[i]);
    j["iae_sum"] = Number(c.iae.sum());
    j["max_thrust"] = Number(c.max_thrust);
    if (rotors) {
      j["rotor_thrust"] = {{"min", Number(c.min_rotor_thrust)},
                           {"max", Number(c.max_rotor_thrust)}};
    }
    j["failed"] = c.failed;
    cases.push_back(j);
  }
  return {{"cases", cases},
          {"total_iae", Number(r.total_iae)},
          {"max_spectral_abscissa", Number(r.max_abscissa)},
          {"stability_margin", Number(-r.max_abscissa)},
          {"max_thrust", Number(r.max_thrust)}};
}

std::string ReportMarkdown(const DesignConfig& config, const DesignResult& result,
                           const ScheduleReport& designed, const ScheduleReport& paper,
                           const std::string& schedule_path) {
  std::ostringstream md;
  md << "# Gain-schedule design `" << config.name << "`\n\n";
  md << "Schedule: `" << schedule_path << "` (from `" << config.source << "`). "
     << result.evaluations << " simulation-based evaluations; objective (weighted IAE over "
     << config.scenarios.size() << " scenarios x " << config.masses.size() << " masses) "
     << StrFormat("%.4f", result.start_evaluation.objective) << " at the start, "
     << StrFormat("%.4f", result.evaluation.objective) << " designed.\n\n";
  md << "Stability over " << StrFormat("%g", config.stability_mass_min) << "-"
     << StrFormat("%g", config.stability_mass_max) << " kg (step "
     << StrFormat("%g", config.stability_mass_step) << " kg): max Re(eig "
     << (config.controller == ControllerType::kDisturbanceAdaptive ? "A2 with m_hat, delta_hat"
                                                                   : "A2")
     << ") designed " << StrFormat("%.4f", designed.max_abscissa)
     << " 1/s (required <= " << StrFormat("%g", -config.margin) << "), Table 2 "
     << StrFormat("%.4f", paper.max_abscissa) << " 1/s.\n\n";
  if (config.controller == ControllerType::kDisturbanceAdaptive) {
    const auto gains = [](const DisturbanceEstimatorParameters& d) {
      return StrFormat("rate c = [%.4g, %.4g, %.4g] 1/s, leakage sigma = [%.4g, %.4g, %.4g] 1/s",
                       d.rate.x(), d.rate.y(), d.rate.z(), d.leakage.x(), d.leakage.y(),
                       d.leakage.z());
    };
    md << "Controller disturbance_adaptive: designed " << gains(result.disturbance)
       << "; Table 2 is flown at the initial " << gains(InitialDisturbanceGains(config)) << ".\n\n";
  }
  if (!result.evaluation.constraints.empty()) {
    md << "Further constraints of the design (value <= 0 is met):";
    for (const ConstraintValue& c : result.evaluation.constraints) {
      md << " " << c.name << " " << StrFormat("%.4g", c.value) << (c.ok() ? " (met)" : " (NOT met)")
         << ";";
    }
    md << "\n\n";
  }
  if (!designed.cases.empty()) {
    md << "| case | schedule | IAE x | IAE y | IAE z | IAE alpha | IAE beta | sum | max thrust "
          "[N] |\n|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < designed.cases.size(); ++i) {
      for (int k = 0; k < 2; ++k) {
        const FlightCaseResult& c = k == 0 ? paper.cases[i] : designed.cases[i];
        md << "| " << c.scenario << " | " << (k == 0 ? "Table 2" : "designed") << " |";
        for (int j = 0; j < 5; ++j) md << " " << StrFormat("%.4f", c.iae[j]) << " |";
        md << " " << StrFormat("%.4f", c.iae.sum()) << " | " << StrFormat("%.2f", c.max_thrust)
           << " |\n";
      }
    }
    md << "\nSummed IAE of the report cases: Table 2 " << StrFormat("%.4f", paper.total_iae)
       << ", designed " << StrFormat("%.4f", designed.total_iae) << " ("
       << StrFormat("%.1f", 100.0 * (1.0 - designed.total_iae / paper.total_iae)) << " % lower).\n";
  }
  md << "\nWritten by " << SlungVersionLine() << ".\n";
  return md.str();
}

void WritePlots(const std::string& dir, const GainSchedule& designed, const DesignConfig& config,
                const DisturbanceEstimatorParameters& designed_disturbance,
                const DisturbanceEstimatorParameters& default_disturbance) {
  PaperGainSchedule paper;
  std::vector<double> masses = config.StabilityMasses();
  const double length = config.scenarios.front().vehicle.cable_length;
  const double gravity = config.scenarios.front().vehicle.gravity;
  // Gains vs mass.
  const char* names[] = {"K_pq,xy [1/s^2]", "K_pq,z [1/s^2]", "K_dq,xy [1/s]",
                         "K_dq,z [1/s]",    "K_pL [1/s^2]",   "K_dL [1/s]"};
  std::vector<Figure> gains(6);
  for (int k = 0; k < 6; ++k) {
    gains[k].title = names[k];
    gains[k].xlabel = "payload mass [kg]";
    gains[k].ylabel = names[k];
    for (int s = 0; s < 2; ++s) {
      const GainSchedule& schedule = s == 0 ? static_cast<const GainSchedule&>(paper) : designed;
      PlotSeries series{s == 0 ? "Table 2" : "designed", {}, {}};
      for (double m : masses) {
        const PositionGains g = schedule.Evaluate(m);
        const double v[] = {g.kpq.x(), g.kpq.z(), g.kdq.x(), g.kdq.z(), g.kpl.x(), g.kdl.x()};
        series.x.push_back(m);
        series.y.push_back(v[k]);
      }
      gains[k].series.push_back(series);
    }
  }
  PngOptions grid;
  grid.columns = 2;
  grid.title = "Gains vs payload mass";
  RenderPng(gains, JoinPath(dir, "gains.png"), grid);

  // Pole migration: real parts and |imaginary parts| of the eigenvalues vs mass, one curve per
  // eigenvalue (followed over mass). The y-alpha block has the x-beta spectrum.
  std::vector<Figure> poles(4);
  const bool adaptive = config.controller == ControllerType::kDisturbanceAdaptive;
  Figure abscissa{adaptive ? "Spectral abscissa of the disturbance-adaptive loop (14 states)"
                           : "Spectral abscissa of A2",
                  "payload mass [kg]",
                  "max Re(lambda) [1/s]",
                  {}};
  for (int s = 0; s < 2; ++s) {
    const GainSchedule& schedule = s == 0 ? static_cast<const GainSchedule&>(paper) : designed;
    const std::string who = s == 0 ? "Table 2" : "designed";
    Figure& re = poles[s];
    Figure& im = poles[2 + s];
    re = {who + ": Re(lambda) of A2", "payload mass [kg]", "Re(lambda) [1/s]", {}};
    im = {who + ": |Im(lambda)| of A2", "payload mass [kg]", "|Im(lambda)| [1/s]", {}};
    for (int i = 0; i < 6; ++i) {
      const std::string label =
          i < 4 ? "x-beta " + std::to_string(i + 1) : "z " + std::to_string(i - 3);
      re.series.push_back({label, {}, {}});
      im.series.push_back({label, {}, {}});
    }
    PlotSeries ab{who, {}, {}};
    std::vector<Eigen::VectorXcd> e4, e2;
    for (double m : masses) {
      const PositionGains g = schedule.Evaluate(m);
      e4.push_back(XBetaBlock(g, length, gravity).eigenvalues());
      e2.push_back(VerticalBlock(g).eigenvalues());
      ab.x.push_back(m);
      ab.y.push_back(DesignAbscissa(schedule, config,
                                    s == 0 ? default_disturbance : designed_disturbance, {m}));
    }
    // Followed over mass: sorting each spectrum would swap curves where they cross.
    e4 = TrackEigenvalues(std::move(e4));
    e2 = TrackEigenvalues(std::move(e2));
    for (size_t k = 0; k < masses.size(); ++k) {
      for (int i = 0; i < 6; ++i) {
        const std::complex<double> l = i < 4 ? e4[k][i] : e2[k][i - 4];
        re.series[i].x.push_back(masses[k]);
        re.series[i].y.push_back(l.real());
        im.series[i].x.push_back(masses[k]);
        im.series[i].y.push_back(std::abs(l.imag()));
      }
    }
    abscissa.series.push_back(ab);
  }
  PlotSeries bound{"-margin", masses, std::vector<double>(masses.size(), -config.margin)};
  abscissa.series.push_back(bound);
  PngOptions two;
  two.columns = 2;
  two.title = "Pole migration over payload mass";
  RenderPng(poles, JoinPath(dir, "poles.png"), two);
  RenderPng(abscissa, JoinPath(dir, "abscissa.png"));
}

// The design file's scenarios (objective and report) read again with `--set` over each file.
DesignConfig WithSets(DesignConfig config, const std::vector<std::string>& sets) {
  if (sets.empty()) return config;
  const auto reload = [&](const std::vector<std::string>& files, std::vector<Scenario>* out) {
    for (size_t i = 0; i < files.size(); ++i) {
      (*out)[i] = LoadScenarioWithSets(files[i], sets);
      Scenario& s = (*out)[i];
      if (s.controller != ControllerType::kVarParam && s.controller != config.controller) {
        throw BadInput{files[i] + " with --set: a design flies controller.type: var_param" +
                       (config.controller == ControllerType::kVarParam
                            ? std::string()
                            : std::string(" or ") + ControllerTypeName(config.controller))};
      }
      if (config.controller == ControllerType::kDisturbanceAdaptive) {
        // As the design file reads it: the design's controller at the initial gains.
        const DisturbanceEstimatorParameters d = InitialDisturbanceGains(config);
        s.controller = config.controller;
        s.disturbance_estimator.rate = d.rate;
        s.disturbance_estimator.leakage = d.leakage;
      }
    }
  };
  reload(config.scenario_files, &config.scenarios);
  reload(config.report_files, &config.report_scenarios);
  return config;
}

}  // namespace

int RunDesignCommand(const DesignCommandOptions& options) {
  const DesignConfig config = WithSets(LoadDesignConfig(options.config), options.sets);
  // The output paths are checked before the design runs; the schedule, its summaries and
  // the plots are staged and moved into place together at the end.
  const std::filesystem::path out(options.out);
  if (options.out.empty()) throw BadInput{"--out: the output path is empty"};
  if (IsExistingDirectory("--out", options.out) || !out.has_filename()) {
    throw BadInput{"--out '" + options.out +
                   "' is a directory; expected the schedule file to write, e.g. "
                   "out/design/designed.yaml"};
  }
  StagedOutput output(out.has_parent_path() ? out.parent_path().string() : std::string("."));
  std::unique_ptr<StagedOutput> plots_output;
  if (!options.plots.empty()) plots_output = std::make_unique<StagedOutput>(options.plots);
  const std::string schedule_name = out.filename().string();
  const auto start = std::chrono::steady_clock::now();
  DesignOptions design_options;
  design_options.jobs = options.jobs;
  double last_best = std::numeric_limits<double>::infinity();
  if (!options.quiet) {
    design_options.progress = [&](const DesignProgress& p) {
      const bool improved = p.have_feasible && p.best_objective < last_best;
      if (improved || p.evaluations % 25 == 0 || p.evaluations <= 3) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf(
            "[%6.1f s] %-6s eval %4d  objective %9.4f  abscissa %8.4f  thrust %6.2f  %-10s "
            "best feasible %s%s\n",
            t, p.stage.c_str(), p.evaluations, p.objective, p.max_abscissa, p.max_thrust,
            p.feasible ? "feasible" : "infeasible",
            p.have_feasible ? StrFormat("%.4f", p.best_objective).c_str() : "none",
            p.worst_constraint.empty()
                ? ""
                : StrFormat("  worst %s %.4g", p.worst_constraint.c_str(), p.worst_constraint_value)
                      .c_str());
        std::fflush(stdout);
      }
      if (p.have_feasible) last_best = p.best_objective;
    };
  }
  const DesignResult result = DesignGainSchedule(config, design_options);
  if (!result.feasible) {
    std::string further;
    for (const ConstraintValue& c : result.start_evaluation.constraints) {
      further += StrFormat("; %s %.4g (needs <= 0)", c.name.c_str(), c.value);
    }
    std::fprintf(stderr,
                 "slung: design: no feasible schedule found in %d evaluations (start: max "
                 "Re(eig A2) %.4g 1/s, required <= %.4g; max thrust %.4g N, limit %.4g N%s%s)\n",
                 result.evaluations, result.start_evaluation.max_abscissa, -config.margin,
                 result.start_evaluation.max_thrust, config.max_thrust, further.c_str(),
                 result.start_evaluation.simulation_failed ? "; a simulation failed" : "");
    return kVerificationFailed;
  }
  SaveGainSchedule(*result.schedule, output.Staged(schedule_name));

  // A disturbance-adaptive design is compared with Table 2 at the undesigned (initial) rates.
  const DisturbanceEstimatorParameters initial = InitialDisturbanceGains(config);
  const ScheduleReport designed =
      Report(*result.schedule, config, result.disturbance, options.jobs);
  const ScheduleReport paper = Report(PaperGainSchedule(), config, initial, options.jobs);
  nlohmann::json summary;
  summary["design"] = config.name;
  summary["slung"] = SlungBuildJson();
  summary["config"] = config.source;
  summary["schedule"] = options.out;
  summary["evaluations"] = result.evaluations;
  summary["smooth_stage"] = {{"status", result.smooth_status},
                             {"h2_cost_start", Number(result.smooth_cost_start)},
                             {"h2_cost", Number(result.smooth_cost)}};
  summary["local_stage"] = result.local_status;
  summary["objective"] = {{"start", Number(result.start_evaluation.objective)},
                          {"designed", Number(result.evaluation.objective)}};
  summary["design_cases_max_thrust"] = Number(result.evaluation.max_thrust);
  summary["controller"] = ControllerTypeName(config.controller);
  if (config.controller == ControllerType::kDisturbanceAdaptive) {
    const auto gains = [](const DisturbanceEstimatorParameters& d) {
      return nlohmann::json{{"rate", {d.rate.x(), d.rate.y(), d.rate.z()}},
                            {"leakage", {d.leakage.x(), d.leakage.y(), d.leakage.z()}}};
    };
    summary["disturbance_estimator"] = {{"designed", gains(result.disturbance)},
                                        {"initial", gains(initial)}};
  }
  summary["constraints"] = {
      {"margin", config.margin},
      {"max_thrust", config.max_thrust},
      {"rotor_limits", config.rotor_limits},
      {"reference", config.reference_enabled ? nlohmann::json(config.reference_file) : nullptr},
      {"continuum", config.continuum},
      {"model_uncertainty", config.uncertainty_enabled},
      {"moving_estimate", config.moving_enabled},
      {"stability_masses",
       {config.stability_mass_min, config.stability_mass_max, config.stability_mass_step}}};
  if (!result.evaluation.constraints.empty()) {
    nlohmann::json further = nlohmann::json::array();
    for (const ConstraintValue& c : result.evaluation.constraints) {
      further.push_back({{"name", c.name}, {"value", Number(c.value)}, {"ok", c.ok()}});
    }
    summary["further_constraints"] = further;
  }
  summary["designed"] = ReportJson(designed, config.rotor_limits);
  summary["paper_table2"] = ReportJson(paper, config.rotor_limits);
  if (!designed.cases.empty()) {
    summary["iae_reduction"] = Number(1.0 - designed.total_iae / paper.total_iae);
  }
  std::string stem = schedule_name;
  if (out.extension() == ".yaml" || out.extension() == ".yml") stem = out.stem().string();
  WriteJson(output.Staged(stem + ".summary.json"), summary);
  WriteFileAtomically(output.Staged(stem + ".summary.md"),
                      ReportMarkdown(config, result, designed, paper, options.out));
  if (plots_output) {
    WritePlots(plots_output->staging(), *result.schedule, config, result.disturbance, initial);
  }
  output.Commit();
  if (plots_output) plots_output->Commit();

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "design %s: objective %.4f (start %.4f) after %d evaluations in %.1f s; max "
      "Re(eig %s) %.4f 1/s (Table 2 %.4f); wrote %s\n",
      config.name.c_str(), result.evaluation.objective, result.start_evaluation.objective,
      result.evaluations, wall,
      config.controller == ControllerType::kDisturbanceAdaptive ? "A2 with m_hat, delta_hat" : "A2",
      designed.max_abscissa, paper.max_abscissa, options.out.c_str());
  if (!designed.cases.empty()) {
    std::printf("  summed IAE of %zu report cases: designed %.4f, Table 2 %.4f (%.1f %% lower)\n",
                designed.cases.size(), designed.total_iae, paper.total_iae,
                100.0 * (1.0 - designed.total_iae / paper.total_iae));
  }
  return kOk;
}

}  // namespace slung::cli
