// Design and reproduction from Python: the gain-schedule design of `slung design` (the
// schedule and the bytes of its file) and the paper's comparison of `slung reproduce`
// (Table 3's η, table3.csv's text, and optionally the whole report).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "common/staged_output.h"
#include "config/design_config.h"
#include "config/gain_schedule_yaml.h"
#include "design/gain_schedule_optimizer.h"
#include "reports/reproduction.h"
#include "reports/reproduction_job.h"
#include "reports/reproduction_report.h"

namespace slung::python {
namespace {

py::dict EvaluationDict(const ScheduleEvaluation& e) {
  py::dict out;
  out["objective"] = e.objective;
  out["max_abscissa"] = e.max_abscissa;
  out["max_thrust"] = e.max_thrust;
  out["feasible"] = e.feasible();
  return out;
}

// `slung design CONFIG`: the search, with the schedule as an object and as the YAML text that
// `slung design --out` writes (only when feasible: the CLI writes nothing otherwise).
py::dict Design(const std::string& path, int jobs) {
  const DesignConfig config = LoadDesignConfig(path);
  DesignOptions options;
  options.jobs = jobs;
  DesignResult result;
  {
    py::gil_scoped_release release;
    result = DesignGainSchedule(config, options);
  }
  py::dict out;
  out["name"] = config.name;
  out["feasible"] = result.feasible;
  out["evaluations"] = result.evaluations;
  out["start"] = EvaluationDict(result.start_evaluation);
  out["designed"] = EvaluationDict(result.evaluation);
  out["smooth_status"] = result.smooth_status;
  out["local_status"] = result.local_status;
  out["smooth_cost_start"] = result.smooth_cost_start;
  out["smooth_cost"] = result.smooth_cost;
  out["x"] = Eigen::VectorXd(result.x);
  out["x_names"] = ScheduleParametrization(config).Names();
  out["controller"] = ControllerTypeName(config.controller);
  // disturbance_adaptive: the designed estimator rates and leakages that go with the schedule.
  out["disturbance"] = config.controller == ControllerType::kDisturbanceAdaptive
                           ? py::cast(result.disturbance)
                           : py::object(py::none());
  out["schedule_yaml"] = result.feasible ? py::object(py::str(EmitGainSchedule(*result.schedule)))
                                         : py::object(py::none());
  out["schedule"] = py::cast(std::unique_ptr<GainSchedule>(std::move(result.schedule)));
  return out;
}

py::dict Channels(const double (&values)[5]) {
  py::dict out;
  for (int c = 0; c < 5; ++c) out[kTable3Channels[c]] = values[c];
  return out;
}

py::dict FlightDict(const ReproductionFlight& f) {
  double iae[5];
  for (int c = 0; c < 5; ++c) iae[c] = ChannelMetricsOf(f.metrics, c).iae;
  py::dict out;
  out["iae"] = Channels(iae);
  out["peak_tilt"] = f.peak_tilt;
  out["simulated_time"] = f.result.simulated_time;
  return out;
}

py::dict CaseDict(const ReproductionCase& c) {
  double eta[5], paper[5];
  py::list same_side;
  for (int k = 0; k < 5; ++k) {
    eta[k] = ChannelEta(c.eta, k);
    paper[k] = c.paper.paper_eta[k];
    same_side.append(SameSideAsPaper(c, k));
  }
  py::dict d;
  d["name"] = c.paper.name;
  d["title"] = c.paper.title;
  d["payload_mass"] = c.paper.payload_mass;
  d["eta"] = Channels(eta);
  d["paper_eta"] = Channels(paper);
  d["same_side_as_paper"] = same_side;
  d["var_param"] = FlightDict(c.var_param);
  d["smc"] = FlightDict(c.smc);
  return d;
}

// The report's files under `output`, as paths in its target (the files exist once committed).
py::dict FilesDict(const ReportFiles& files, const StagedOutput& output) {
  const auto final_paths = [&](const std::vector<std::string>& staged) {
    std::vector<std::string> paths;
    for (const std::string& path : staged) paths.push_back(output.Final(path));
    return paths;
  };
  py::dict written;
  written["markdown"] = output.Final(files.markdown);
  written["html"] = output.Final(files.html);
  written["table3"] = output.Final(files.table3);
  written["figures"] = final_paths(files.figures);
  written["animations"] = final_paths(files.animations);
  written["runs"] = final_paths(files.runs);
  written["figures_note"] = files.figures_note;
  return written;
}

// `slung reproduce`: both controllers on the paper's cases; with `out`, the whole report of
// `slung reproduce --out` (the same ReproductionJob), written all-or-nothing through a
// StagedOutput as the CLI writes it.
py::dict Reproduce(const ReproductionJobOptions& options, const std::string& out_dir) {
  std::vector<ReproductionCase> cases;
  py::dict out;
  if (out_dir.empty()) {
    ReproductionOptions run;
    run.cases = options.cases;
    run.jobs = options.jobs;
    py::gil_scoped_release release;
    cases = RunReproduction(run);
  } else {
    const ReproductionJob job(options);  // reads every input before anything is written
    StagedOutput output(out_dir);
    ReproductionJobResult result;
    {
      py::gil_scoped_release release;
      result = job.Run(output.staging());
    }
    output.Commit();
    cases = std::move(result.cases);
    out["files"] = FilesDict(result.files, output);
  }
  py::list case_list;
  for (const ReproductionCase& c : cases) case_list.append(CaseDict(c));
  const Table3Agreement agreement = CountTable3Agreement(cases);
  out["cases"] = case_list;
  out["table3_csv"] = FormatTable3Csv(cases);
  out["agreement"] = py::make_tuple(agreement.same, agreement.total);
  return out;
}

}  // namespace

void BindCampaigns(py::module_& m) {
  m.def("EmitGainSchedule", &EmitGainSchedule, py::arg("schedule"),
        "The YAML text of a Table 2 or knot schedule, as `slung design --out` writes it.");
  m.def("_design", &Design, py::arg("path"), py::arg("jobs") = 0,
        "Runs the gain-schedule design of DESIGN.yaml (docs/design.md) as `slung design` does; "
        "returns feasible, evaluations, start/designed {objective, max_abscissa, max_thrust, "
        "feasible}, the stages' statuses, x and x_names (the decision vector), schedule (a "
        "KnotGainSchedule) and schedule_yaml (the bytes `slung design --out` writes; None if no "
        "feasible schedule was found, when the CLI writes nothing). Deterministic whatever "
        "`jobs`. Raises ConfigError for a bad file.");
  py::class_<ReproductionJobOptions>(m, "ReproductionJobOptions",
                                     "What slung.reproduce(out=...) writes (reports/"
                                     "reproduction_job.h): the options of `slung reproduce`.")
      .def(py::init<>())
      .def_readwrite("cases", &ReproductionJobOptions::cases)
      .def_readwrite("jobs", &ReproductionJobOptions::jobs)
      .def_readwrite("figures", &ReproductionJobOptions::figures)
      .def_readwrite("design", &ReproductionJobOptions::design)
      .def_readwrite("designed_schedule", &ReproductionJobOptions::designed_schedule)
      .def_readwrite("guarantees", &ReproductionJobOptions::guarantees)
      .def_readwrite("conditions", &ReproductionJobOptions::conditions)
      .def_readwrite("condition_files", &ReproductionJobOptions::condition_files)
      .def_readwrite("wind", &ReproductionJobOptions::wind)
      .def_readwrite("search_roots", &ReproductionJobOptions::search_roots);
  m.def("_reproduce", &Reproduce, py::arg("options"), py::arg("out") = "",
        "The paper's comparison of `slung reproduce` on options.cases (names as --cases; "
        "empty: all four): per case eta, paper_eta, same_side_as_paper and each controller's "
        "IAE; table3_csv (table3.csv's text); agreement (same, total). With `out`, also writes "
        "the whole report there as `slung reproduce --out` does, all or nothing, and returns "
        "the written paths as files.");
}

}  // namespace slung::python
