#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "campaigns/payload_capacity.h"

namespace slung {

/// capacity.json: the vehicle's thrust limit, the search settings and, per controller, the
/// capacity, the bracketing flights and every flight (non-finite numbers as null).
nlohmann::json CapacityToJson(const CapacityResult& result);
/// capacity.md: the same as tables; `source` names the scenario file.
std::string CapacityMarkdown(const CapacityResult& result, const std::string& source);
/// The summary table printed by `slung capacity`.
std::string CapacityTable(const CapacityResult& result);

}  // namespace slung
