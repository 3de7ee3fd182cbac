#pragma once

// The YAML tree behind ConfigReader. Included only by config/*.cc: yaml-cpp is private to the
// config layer (tests/layering_test.cc checks it).

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "config/config_reader.h"

namespace slung {

struct ConfigReader::Node {
  YAML::Node yaml;
};

/// A reader of `node` (a mapping) for messages naming `source` and key prefix `prefix`.
inline ConfigReader MakeConfigReader(YAML::Node node, std::string source, std::string prefix) {
  return ConfigReader(std::make_shared<const ConfigReader::Node>(ConfigReader::Node{node}),
                      std::move(source), std::move(prefix));
}

/// The YAML node at `key` of `reader`'s mapping (undefined if absent).
inline YAML::Node YamlAt(const ConfigReader& reader, const std::string& key) {
  return reader.node().yaml[key];
}

/// The offset of the first byte of `text` that is not well-formed UTF-8, or npos.
size_t InvalidUtf8(const std::string& text);
/// Throws ConfigError naming `source`, the line and the byte of the first malformed UTF-8.
void CheckUtf8(const std::string& text, const std::string& source);

/// `node` as YAML text (YAML::Load of it gives back an equal node).
inline std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

}  // namespace slung
