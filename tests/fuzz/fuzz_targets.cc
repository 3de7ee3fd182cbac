#include "tests/fuzz/fuzz_targets.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "campaigns/sweep_journal.h"
#include "closed_loop/closed_loop.h"
#include "config/config_error.h"
#include "config/design_config.h"
#include "config/gain_schedule_yaml.h"
#include "config/scenario.h"
#include "config/scenario_overlay.h"
#include "config/sweep_config.h"
#include "slung_source_paths.h"
#include "systems/framework/diagram.h"

namespace slung::fuzz {
namespace {

std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Relative file names inside designs and sweeps resolve as they do for the examples.
std::string Examples(const std::string& folder) {
  return std::string(SLUNG_SOURCE_DIR) + "/examples/" + folder;
}

void Scenario(const std::uint8_t* data, std::size_t size) {
  try {
    ParseScenario(Text(data, size), "fuzz.yaml", Examples("scenarios"));
  } catch (const ConfigError&) {
  }
}

void Schedule(const std::uint8_t* data, std::size_t size) {
  try {
    ParseGainSchedule(Text(data, size), "fuzz.yaml");
  } catch (const ConfigError&) {
  }
}

void Design(const std::uint8_t* data, std::size_t size) {
  try {
    ParseDesignConfig(Text(data, size), "fuzz.yaml", Examples("designs"));
  } catch (const ConfigError&) {
  }
}

void Sweep(const std::uint8_t* data, std::size_t size) {
  try {
    ParseSweepConfig(Text(data, size), "fuzz.yaml", Examples("sweeps"));
  } catch (const ConfigError&) {
  }
}

// One journal line per input line; the first byte chooses the number of metrics.
void Journal(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const size_t metrics = data[0] % 8;
  const std::string text = Text(data + 1, size - 1);
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::optional<SweepFlight> flight =
        SweepFlightFromJsonLine(text.substr(start, end - start), metrics);
    if (flight && flight->metrics.size() != metrics) std::abort();  // a wrong line accepted
    start = end + 1;
  }
}

// `slung simulate`'s path up to the first step: the file, a --set built from its first line,
// the closed loop built and its derivatives evaluated once.
void Simulate(const std::uint8_t* data, std::size_t size) {
  std::string text = Text(data, size);
  std::vector<std::string> sets;
  if (text.rfind("#set ", 0) == 0) {
    const size_t end = text.find('\n');
    sets.push_back(text.substr(5, end == std::string::npos ? std::string::npos : end - 5));
  }
  try {
    const ScenarioOverlay overlay(text, Examples("scenarios") + "/fuzz.yaml",
                                  ParseSetArguments(sets), "--set");
    const slung::Scenario scenario = overlay.ParseBase("fuzz.yaml");
    ClosedLoop loop = BuildClosedLoop(scenario, /*log=*/false);
    std::unique_ptr<Context> context = loop.diagram->CreateDefaultContext();
    Eigen::VectorXd xdot(loop.diagram->num_continuous_states());
    loop.diagram->CalcTimeDerivatives(*context, xdot);
  } catch (const ConfigError&) {
  }
}

}  // namespace

const std::vector<FuzzTarget>& FuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"scenario", "scenarios", Scenario},
      {"schedule", "schedules", Schedule},
      {"design", "designs", Design},
      {"sweep", "sweeps", Sweep},
      {"journal", "", Journal},
      {"simulate", "scenarios", Simulate},
  };
  return targets;
}

const FuzzTarget& FindFuzzTarget(const std::string& name) {
  for (const FuzzTarget& t : FuzzTargets()) {
    if (t.name == name) return t;
  }
  std::fprintf(stderr, "no fuzz target '%s'\n", name.c_str());
  std::abort();
}

}  // namespace slung::fuzz
