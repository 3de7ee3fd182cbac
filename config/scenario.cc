#include "config/scenario.h"

#include <filesystem>

#include "common/string_format.h"
#include "config/config_reader.h"
#include "config/internal/scenario_reader.h"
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

void ReadController(const ConfigReader& r, const std::string& base, Scenario* s) {
  ReadSection(r, "controller", base, s);
  ReadSection(r.Child("attitude"), "controller.attitude", base, s);
  ReadSection(r.Child("disturbance"), "controller.disturbance", base, s);
}

void ReadVehicle(const ConfigReader& r, const std::string& base, Scenario* s) {
  ReadSection(r, "vehicle", base, s);
  ReadSection(r.Child("cable"), "vehicle.cable", base, s);
}

void ReadDisturbance(const ConfigReader& r, Scenario* s) {
  r.ExpectKeys(SectionKeys("disturbance"));
  ReadSection(r.Child("drag"), "disturbance.drag", "", s);
}

Scenario Read(const ConfigReader& root, const std::string& base) {
  root.ExpectKeys(SectionKeys(""));
  Scenario s;
  ReadVehicle(root.Child("vehicle"), base, &s);
  const ConfigReader payload = root.Child("payload");
  ReadSection(payload, "payload", base, &s);
  ReadSection(root.Child("initial_state"), "initial_state", base, &s);
  ReadController(root.Child("controller"), base, &s);
  ReadDisturbance(root.Child("disturbance"), &s);
  // The top level: name, seed and the optional real-conditions sections.
  ReadKeys(root, "", base, &s);
  if (s.wind.enabled && !s.drag_enabled) {
    root.Fail("wind", "wind acts through the drag law: needs disturbance.drag.enabled: true");
  }
  // trajectory.type first, then the keys of that type: not every key of the section is allowed.
  ReadKeys(root.Child("trajectory"), "trajectory", base, &s);
  ReadSection(root.Child("simulation"), "simulation", base, &s);
  // Times are checked against the file's simulation.duration, so only after it is read.
  for (const Gust& g : s.wind.gusts) {
    if (g.start >= s.duration) {
      root.Child("wind").Fail("gusts", "expected every gust to start before simulation.duration");
    }
  }
  for (Scenario::PayloadChange& change : s.payload_changes) {
    if (change.release) change.mass = s.hook_mass;
  }
  if (s.payload_on_ground) {
    const double height = s.initial_position.z() - s.vehicle.ground_height;
    if (!(height > 0.0 && height < s.vehicle.cable_length)) {
      root.Child("initial_state")
          .Fail("position",
                "with payload.initial: on_ground, expected the vehicle above the "
                "ground by less than the cable's length: z in (" +
                    StrFormat("%g", s.vehicle.ground_height) + ", " +
                    StrFormat("%g", s.vehicle.ground_height + s.vehicle.cable_length) +
                    ") m, got " + StrFormat("%g", s.initial_position.z()));
    }
    if (s.initial_swing.norm() != 0.0 || s.initial_swing_rate.norm() != 0.0) {
      root.Child("initial_state")
          .Fail("swing", "not used with payload.initial: on_ground (the payload rests below)");
    }
  }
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

Scenario ReadScenario(const ConfigReader& root, const std::string& base_directory) {
  return Read(root, base_directory);
}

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
