#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "config/config_reader.h"
#include "config/scenario.h"

// The readers and writers of the scenario keys of kind kCustom, reached through the key table
// (config/scenario_keys.cc). Each reader takes the reader of the key's section and the
// directory relative file names are resolved against; each writer fills its part of
// summary.json's root object. For config/ only.
namespace slung::scenario_sections {

void ReadName(const ConfigReader& root, const std::string& base, Scenario* s);
void WriteName(const Scenario& s, nlohmann::json* j);
void ReadPayloadChanges(const ConfigReader& payload, const std::string& base, Scenario* s);
void WritePayloadChanges(const Scenario& s, nlohmann::json* j);
void ReadPayloadInitial(const ConfigReader& payload, const std::string& base, Scenario* s);
void WritePayloadInitial(const Scenario& s, nlohmann::json* j);
void ReadQuaternion(const ConfigReader& initial_state, const std::string& base, Scenario* s);
void WriteQuaternion(const Scenario& s, nlohmann::json* j);
void ReadGainSchedule(const ConfigReader& controller, const std::string& base, Scenario* s);
void WriteGainSchedule(const Scenario& s, nlohmann::json* j);
/// At most controller.max_mass_estimate, so read after it.
void ReadInitialMassEstimate(const ConfigReader& controller, const std::string& base, Scenario* s);
void WriteInitialMassEstimate(const Scenario& s, nlohmann::json* j);
void ReadSmc(const ConfigReader& controller, const std::string& base, Scenario* s);
/// The resolved design, surface and shaper, with controller.type: smc only.
void WriteSmc(const Scenario& s, nlohmann::json* j);
void ReadSeed(const ConfigReader& root, const std::string& base, Scenario* s);
void WriteSeed(const Scenario& s, nlohmann::json* j);
/// The derived thrust-to-weight ratio 4 t_max / ((m_q + m_p) g), beside the rotor keys.
void WriteThrustToWeight(const Scenario& s, nlohmann::json* j);
void ReadGusts(const ConfigReader& wind, const std::string& base, Scenario* s);
void WriteGusts(const Scenario& s, nlohmann::json* j);
/// The keys of trajectory.type's kind (position; radius ... center; waypoints), read after it.
void ReadTrajectoryShape(const ConfigReader& trajectory, const std::string& base, Scenario* s);
void WriteTrajectoryShape(const Scenario& s, nlohmann::json* j);

}  // namespace slung::scenario_sections
