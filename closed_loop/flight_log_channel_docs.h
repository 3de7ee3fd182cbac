#pragma once

#include <string>
#include <vector>

namespace slung {

/// What one column of trajectory.csv holds, as docs/outputs.md lists it.
struct FlightLogChannelDoc {
  const char* name;     ///< the CSV header, "t" then FlightLogChannels::ChannelLabels()
  const char* unit;     ///< SI unit, "" for a pure number
  const char* frame;    ///< "inertial" (z up), "body", "cable" or "—"
  const char* meaning;  ///< what it is and where it comes from in the diagram
};

/// Every column of trajectory.csv in file order, "t" first. A test checks the names against
/// FlightLogChannels::ChannelLabels() and docs/outputs.md against FlightLogChannelsMarkdown().
const std::vector<FlightLogChannelDoc>& FlightLogChannelDocs();

/// The column table of docs/outputs.md (header included), one row per column.
std::string FlightLogChannelsMarkdown();

}  // namespace slung
