#include "config/controller_type.h"

#include <array>
#include <utility>

namespace slung {
namespace {

// The one name table.
constexpr std::array<std::pair<ControllerType, const char*>, 3> kNames = {{
    {ControllerType::kVarParam, "var_param"},
    {ControllerType::kSmc, "smc"},
    {ControllerType::kDisturbanceAdaptive, "disturbance_adaptive"},
}};

}  // namespace

const char* ControllerTypeName(ControllerType type) {
  for (const auto& [t, name] : kNames) {
    if (t == type) return name;
  }
  return "unknown";
}

const std::vector<std::string>& ControllerTypeNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& entry : kNames) v.emplace_back(entry.second);
    return v;
  }();
  return names;
}

std::optional<ControllerType> ParseControllerType(const std::string& name) {
  for (const auto& [type, n] : kNames) {
    if (name == n) return type;
  }
  return std::nullopt;
}

}  // namespace slung
