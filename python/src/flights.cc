// Flights in one call: scenarios from files or dicts, dotted overrides as the CLI's --set, and
// a flight's log as numpy views of the recorded TimeSeries.
#include <algorithm>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "campaigns/payload_capacity.h"
#include "closed_loop/flight_warnings.h"
#include "closed_loop/scenario_runner.h"
#include "common/version.h"
#include "config/config_error.h"
#include "config/config_reader.h"
#include "config/scenario.h"
#include "config/scenario_overlay.h"
#include "reports/capacity_report.h"

namespace slung::python {
namespace {

// A scenario as read: its text, where it came from, the overrides set over it, and the
// resolved result.
struct ScenarioHandle {
  std::string text;
  std::string path;  // the file; empty for a dict
  std::string source;
  std::string base_directory = ".";
  ScenarioOverlay::Values overrides;  // dotted key -> value as YAML text
  Scenario scenario;
};

// One flight with the CLI's summary.json (MakeSummary, the slung build, the warnings).
struct Flight {
  Scenario scenario;
  FlightResult result;
  nlohmann::json summary;
  std::vector<std::string> warnings;
};

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string SetsSource(const std::string& source, const ScenarioOverlay::Values& values) {
  std::string s = source + " with";
  for (const auto& [key, value] : values) s += " --set " + key + "=" + value;
  return s;
}

// The overrides' effect, with the messages of `slung simulate --set` for a file.
Scenario Resolve(const ScenarioHandle& h) {
  if (h.overrides.empty()) {
    return h.path.empty() ? ParseScenario(h.text, h.source, h.base_directory)
                          : LoadScenario(h.path);
  }
  const std::string source = SetsSource(h.source, h.overrides);
  const std::string path =
      h.path.empty() ? (std::filesystem::path(h.base_directory) / "scenario").string() : h.path;
  const ScenarioOverlay overlay(h.text, path, h.overrides, source);
  return overlay.ParseBase(source);
}

ScenarioHandle LoadFile(const std::string& path) {
  ScenarioHandle h;
  h.text = ConfigReader::ReadText(path);
  h.path = path;
  h.source = path;
  h.scenario = LoadScenario(path);
  return h;
}

ScenarioHandle ParseText(std::string text, std::string source, std::string base_directory) {
  ScenarioHandle h;
  h.text = std::move(text);
  h.source = std::move(source);
  h.base_directory = std::move(base_directory);
  h.scenario = Resolve(h);
  return h;
}

ScenarioHandle WithOverrides(const ScenarioHandle& base, const ScenarioOverlay::Values& values) {
  ScenarioHandle h = base;
  h.overrides.insert(h.overrides.end(), values.begin(), values.end());
  h.scenario = Resolve(h);
  return h;
}

std::unique_ptr<Flight> Fly(const ScenarioHandle& h) {
  auto flight = std::make_unique<Flight>();
  flight->scenario = h.scenario;
  {
    py::gil_scoped_release release;  // other Python threads run while this one integrates
    flight->result = RunScenario(flight->scenario);
    flight->summary = MakeSummary(flight->scenario, flight->result);
    flight->summary["slung"] = SlungBuildJson();
    flight->warnings = FlightWarnings(flight->result.log);
    flight->summary["warnings"] = flight->warnings;
  }
  return flight;
}

// The log: "t" and every trajectory.csv column, as views of the recorded TimeSeries (no
// copy): "t" of its times, each channel a strided view of its row-major values. Views keep the
// flight alive.
py::dict LogArrays(py::object self) {
  Flight& flight = self.cast<Flight&>();
  const TimeSeries& log = flight.result.log;
  py::dict out;
  out["t"] = DoubleView(log.times().data(), log.size(), 1, self);
  for (int c = 0; c < log.width(); ++c) {
    out[py::str(log.labels()[c])] =
        DoubleView(log.values().data() + c, log.size(), log.width(), self);
  }
  return out;
}

// `slung capacity SCENARIO`: capacity.json's object, with capacity.md's text and the printed
// table; bad options are ConfigErrors with the CLI's text.
py::dict Capacity(const ScenarioHandle& h, CapacityOptions options) {
  if (!h.scenario.rotors.enabled) {
    throw ConfigError(h.source +
                      ": capacity needs rotors.max_thrust (a thrust limit per rotor, N): add a "
                      "rotors: section, e.g. rotors: {max_thrust: 6}");
  }
  try {
    ResolveCapacityOptions(h.scenario, options);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(h.source + ": " + e.what());
  }
  CapacityResult result;
  {
    py::gil_scoped_release release;
    result = FindPayloadCapacity(h.scenario, options);
  }
  py::dict out = JsonToPython(CapacityToJson(result));
  out["markdown"] = CapacityMarkdown(result, h.source);
  out["table"] = CapacityTable(result);
  return out;
}

}  // namespace

void BindFlights(py::module_& m) {
  py::class_<CapacityCriteria>(m, "CapacityCriteria")
      .def(py::init<>())
      .def_readwrite("max_error_growth", &CapacityCriteria::max_error_growth)
      .def_readwrite("max_final_error", &CapacityCriteria::max_final_error)
      .def_readwrite("max_peak_tension", &CapacityCriteria::max_peak_tension);
  py::class_<CapacityOptions>(m, "CapacityOptions")
      .def(py::init<>())
      .def_readwrite("controllers", &CapacityOptions::controllers)
      .def_readwrite("mass_min", &CapacityOptions::mass_min)
      .def_readwrite("mass_max", &CapacityOptions::mass_max)
      .def_readwrite("tolerance", &CapacityOptions::tolerance)
      .def_readwrite("check_points", &CapacityOptions::check_points)
      .def_readwrite("criteria", &CapacityOptions::criteria)
      .def_readwrite("jobs", &CapacityOptions::jobs);
  m.def("_capacity", &Capacity, py::arg("scenario"), py::arg("options"));
  py::class_<ScenarioHandle>(m, "_ScenarioHandle")
      .def_readonly("text", &ScenarioHandle::text)
      .def_readonly("path", &ScenarioHandle::path)
      .def_readonly("source", &ScenarioHandle::source)
      .def_readonly("overrides", &ScenarioHandle::overrides)
      .def_property_readonly("name", [](const ScenarioHandle& h) { return h.scenario.name; })
      .def_property_readonly("duration",
                             [](const ScenarioHandle& h) { return h.scenario.duration; })
      .def("resolved",
           [](const ScenarioHandle& h) { return JsonToPython(ScenarioToJson(h.scenario)); });
  m.def("_load_scenario_file", &LoadFile, py::arg("path"));
  m.def("_parse_scenario_text", &ParseText, py::arg("text"), py::arg("source"),
        py::arg("base_directory") = ".");
  m.def("_with_overrides", &WithOverrides, py::arg("scenario"), py::arg("values"));
  m.def("_fly", &Fly, py::arg("scenario"));
  // For bench/python_bench.py: the least CPU time of this thread over `repeats` in-process
  // C++ flights (RunScenario, MakeSummary, warnings), with no Python in between, in seconds.
  // CPU time, because the machines that run it are shared.
  m.def(
      "_cpp_flight_cpu_seconds",
      [](const ScenarioHandle& h, int repeats) {
        py::gil_scoped_release release;
        double best = 1e300;
        for (int i = 0; i < repeats; ++i) {
          const double start = ThreadCpuSeconds();
          const FlightResult result = RunScenario(h.scenario);
          nlohmann::json summary = MakeSummary(h.scenario, result);
          summary["warnings"] = FlightWarnings(result.log);
          best = std::min(best, ThreadCpuSeconds() - start);
        }
        return best;
      },
      py::arg("scenario"), py::arg("repeats"));

  py::class_<Flight>(m, "_Flight")
      .def("log", &LogArrays)
      .def("columns",
           [](const Flight& f) {
             std::vector<std::string> c = {"t"};
             c.insert(c.end(), f.result.log.labels().begin(), f.result.log.labels().end());
             return c;
           })
      .def("summary", [](const Flight& f) { return JsonToPython(f.summary); })
      .def("summary_json", [](const Flight& f) { return f.summary.dump(2); })
      .def_readonly("warnings", &Flight::warnings)
      .def_property_readonly("wall_time", [](const Flight& f) { return f.result.wall_time; })
      .def_property_readonly("simulated_time",
                             [](const Flight& f) { return f.result.simulated_time; });
}

}  // namespace slung::python
