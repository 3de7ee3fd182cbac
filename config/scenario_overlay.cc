#include "config/scenario_overlay.h"

#include <filesystem>

#include "config/config_error.h"
#include "config/config_reader.h"
#include "config/internal/scenario_reader.h"
#include "config/internal/yaml_node.h"

namespace slung {
namespace {

// `text` with every byte that is not printable ASCII written as \xHH, for messages.
std::string Printable(const std::string& text) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7F) {
      out += c;
    } else {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
    }
  }
  return out;
}

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// Sets root[a][b]...[leaf] = value, creating the intermediate mappings. yaml-cpp's Node `=`
// assigns through the reference, so walking the tree must rebind with reset().
void SetDotted(YAML::Node root, const std::string& key, const YAML::Node& value,
               const std::string& source) {
  const std::vector<std::string> parts = SplitKey(key);
  YAML::Node node;
  node.reset(root);
  std::string path;
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    path += (path.empty() ? "" : ".") + parts[k];
    YAML::Node child = node[parts[k]];
    if (!child.IsDefined() || child.IsNull()) {
      node[parts[k]] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[parts[k]]);
    } else if (!child.IsMap()) {
      throw ConfigError(source + ": key '" + key + "': '" + path +
                        "' is a value in the scenario, not a section with keys");
    }
    node.reset(child);
  }
  const YAML::Node existing = node[parts.back()];
  if (existing.IsDefined() && existing.IsMap()) {
    throw ConfigError(source + ": key '" + key +
                      "': is a section of the scenario; set one of its keys");
  }
  node[parts.back()] = value;
}

void SetAll(YAML::Node root, const ScenarioOverlay::Values& values, const std::string& source) {
  for (const auto& [key, text] : values) SetDotted(root, key, YAML::Load(text), source);
}

}  // namespace

ScenarioOverlay::ScenarioOverlay(const std::string& scenario_text, const std::string& scenario_path,
                                 const Values& overrides, const std::string& overrides_source) {
  const std::filesystem::path directory = std::filesystem::path(scenario_path).parent_path();
  base_directory_ = directory.empty() ? std::string(".") : directory.string();
  // The file's own checks first (UTF-8, duplicate keys, nesting, ...), so that a message names
  // the file's lines rather than those of the merged text parsed at the end.
  ConfigReader::Parse(scenario_text, scenario_path);
  YAML::Node root;
  try {
    root = YAML::Load(scenario_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(scenario_path + ": malformed YAML at line " +
                      std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(scenario_path + ": expected a YAML mapping at the top level");
  }
  SetAll(root, overrides, overrides_source);
  base_text_ = EmitYaml(root);
  // The overrides reach the tree unchecked (a --set value may be a mapping with keys of its
  // own): the merged text passes the front door too, so that what cannot be read back is a
  // configuration error.
  ConfigReader::Parse(base_text_, overrides_source);
  base_tree_ =
      std::make_shared<const ConfigReader::Node>(ConfigReader::Node{YAML::Load(base_text_)});
}

std::string ScenarioOverlay::Text(const Values& values, std::uint64_t seed,
                                  const std::string& values_source) const {
  YAML::Node root = YAML::Load(base_text_);
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  SetAll(root, values, values_source);
  root["seed"] = std::to_string(seed);
  return EmitYaml(root);
}

Scenario ScenarioOverlay::Parse(const Values& values, std::uint64_t seed,
                                const std::string& values_source,
                                const std::string& scenario_source) const {
  // A sweep reads a thousand flights: set the values on a copy of the parsed tree and read
  // that, rather than writing the merged text and parsing it again. The tree holds the same
  // scalars as the merged text, so a flight that reads reads the same scenario; one that does
  // not goes the way of the text, whose messages name the merged text's lines.
  bool valid_utf8 = InvalidUtf8(values_source) == std::string::npos;
  for (const auto& [key, text] : values) {
    valid_utf8 = valid_utf8 && InvalidUtf8(key) == std::string::npos &&
                 InvalidUtf8(text) == std::string::npos;
  }
  if (valid_utf8 && base_tree_->yaml.IsMap()) {
    try {
      YAML::Node root = YAML::Clone(base_tree_->yaml);
      SetAll(root, values, values_source);
      root["seed"] = std::to_string(seed);
      return ReadScenario(MakeConfigReader(root, scenario_source, ""), base_directory_);
    } catch (const ConfigError&) {
    } catch (const YAML::Exception&) {
    }
  }
  return ParseScenario(Text(values, seed, values_source), scenario_source, base_directory_);
}

Scenario ScenarioOverlay::ParseBase(const std::string& scenario_source) const {
  return ParseScenario(base_text_, scenario_source, base_directory_);
}

ScenarioOverlay::Values ParseSetArguments(const std::vector<std::string>& sets) {
  ScenarioOverlay::Values values;
  for (const std::string& set : sets) {
    const size_t bad = InvalidUtf8(set);
    if (bad != std::string::npos) {
      throw ConfigError("--set '" + Printable(set) + "': invalid UTF-8 (byte " +
                        std::to_string(bad + 1) +
                        " of the argument); pass the value as UTF-8 text");
    }
    const size_t equals = set.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw ConfigError("--set '" + Printable(set) +
                        "': expected KEY=VALUE with a dotted scenario key, e.g. --set "
                        "payload.mass=1.2");
    }
    for (const std::string& part : SplitKey(set.substr(0, equals))) {
      if (part.empty() || part.size() > ConfigReader::kMaxKeyLength ||
          ConfigReader::HasControlCharacter(part)) {
        throw ConfigError("--set '" + Printable(set) +
                          "': expected KEY=VALUE with KEY a dotted name of printable "
                          "characters, at most 128 between dots");
      }
    }
    std::string value = set.substr(equals + 1);
    if (value.empty()) value = "''";  // "key=" sets the empty string, not null
    try {
      YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw ConfigError("--set '" + set + "': the value is not valid YAML: " + e.msg);
    }
    values.emplace_back(set.substr(0, equals), value);
  }
  return values;
}

Scenario LoadScenarioWithSets(const std::string& path, const std::vector<std::string>& sets) {
  if (sets.empty()) return LoadScenario(path);
  const ScenarioOverlay::Values values = ParseSetArguments(sets);
  const std::string text = ConfigReader::ReadText(path);
  std::string source = path + " with";
  for (const std::string& set : sets) source += " --set " + set;
  const ScenarioOverlay overlay(text, path, values, source);
  return overlay.ParseBase(source);
}

}  // namespace slung
