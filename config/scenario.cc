#include "config/scenario.h"

#include <cmath>
#include <filesystem>

#include "config/config_reader.h"
#include "config/scenario_keys.h"
#include "config/smc_setup.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

// A section whose keys are all in ScenarioKeys(): checks them and reads them.
void ReadSection(const ConfigReader& r, const std::string& section, const std::string& base,
                 Scenario* s) {
  r.ExpectKeys(SectionKeys(section));
  ReadKeys(r, section, base, s);
}

void ReadVehicle(const ConfigReader& r, Scenario* s) {
  ReadSection(r, "vehicle", "", s);
  if ((s->vehicle.inertia_diagonal.array() <= 0.0).any()) {
    r.Fail("inertia", "expected 3 positive principal moments (kg m^2)");
  }
}

void ReadInitialState(const ConfigReader& r, Scenario* s) {
  ReadSection(r, "initial_state", "", s);
  if (std::abs(s->initial_swing[1]) >= 1.5) {
    r.Fail("swing", "expected |beta| < 1.5 rad (the payload below the quadrotor, Assumption 2)");
  }
}

void ReadController(const ConfigReader& r, const std::string& base, Scenario* s) {
  ReadSection(r, "controller", base, s);
  if (s->heading.head<2>().norm() < 1e-6) {
    r.Fail("heading", "expected a heading b_1d with a horizontal component");
  }
  ReadSection(r.Child("attitude"), "controller.attitude", base, s);
}

void ReadDisturbance(const ConfigReader& r, Scenario* s) {
  r.ExpectKeys(SectionKeys("disturbance"));
  ReadSection(r.Child("drag"), "disturbance.drag", "", s);
}

void ReadSimulation(const ConfigReader& r, Scenario* s) {
  ReadSection(r, "simulation", "", s);
  if (s->log_period > s->duration) r.Fail("log_period", "expected log_period <= duration");
}

Scenario Read(const ConfigReader& root, const std::string& base) {
  root.ExpectKeys(SectionKeys(""));
  Scenario s;
  ReadVehicle(root.Child("vehicle"), &s);
  const ConfigReader payload = root.Child("payload");
  ReadSection(payload, "payload", base, &s);
  ReadInitialState(root.Child("initial_state"), &s);
  ReadController(root.Child("controller"), base, &s);
  ReadDisturbance(root.Child("disturbance"), &s);
  // The top level: name, seed and the optional real-conditions sections.
  ReadKeys(root, "", base, &s);
  if (s.wind.enabled && !s.drag_enabled) {
    root.Fail("wind", "wind acts through the drag law: needs disturbance.drag.enabled: true");
  }
  for (const Gust& g : s.wind.gusts) {
    if (g.start >= s.duration) {
      root.Child("wind").Fail("gusts", "expected every gust to start before simulation.duration");
    }
  }
  // trajectory.type first, then the keys of that type: not every key of the section is allowed.
  ReadKeys(root.Child("trajectory"), "trajectory", base, &s);
  ReadSimulation(root.Child("simulation"), &s);
  if (!s.payload_changes.empty() && s.payload_changes.back().time >= s.duration) {
    payload.Fail("changes", "expected every change time before simulation.duration (" +
                                std::to_string(s.duration) + " s)");
  }
  if (!s.gain_schedule) s.gain_schedule = std::make_shared<PaperGainSchedule>();
  if (s.controller == ControllerType::kSmc) {
    // The design depends on the schedule (tuning: match_var_param): check it now, so a bad
    // combination is reported as a configuration error rather than at assembly time.
    try {
      ResolveSmcShaper(s);
    } catch (const std::invalid_argument& e) {
      root.Child("controller").Fail("smc", e.what());
    }
  }
  return s;
}

}  // namespace

Scenario LoadScenario(const std::string& path) {
  const ConfigReader root = ConfigReader::Load(path);
  return Read(root, std::filesystem::path(path).parent_path().string());
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& source,
                       const std::string& base_directory) {
  return Read(ConfigReader::Parse(yaml_text, source), base_directory);
}

nlohmann::json ScenarioToJson(const Scenario& s) {
  nlohmann::json j;
  WriteKeys(s, &j);
  return j;
}

}  // namespace slung
