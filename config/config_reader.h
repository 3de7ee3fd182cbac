#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace slung {

/// Bad user input in a configuration file: names the file, the key and what was expected.
/// The command-line tool maps it to exit code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads one YAML mapping of a configuration file with strict checking: every key must be
/// known (an unknown key is reported with the nearest valid one), every value must have the
/// right type and lie in its range. Errors read "FILE: key 'a.b': expected ..., got ...".
class ConfigReader {
 public:
  /// Parses `path`; throws ConfigError for a missing file or malformed YAML.
  static ConfigReader Load(const std::string& path);
  /// Parses YAML text (for tests and inline configs); `source` names it in messages.
  static ConfigReader Parse(const std::string& text, const std::string& source);

  ConfigReader(YAML::Node node, std::string source, std::string prefix);

  /// Throws ConfigError if the mapping has a key outside `allowed`.
  void ExpectKeys(const std::vector<std::string>& allowed) const;
  bool Has(const std::string& key) const;

  double GetDouble(const std::string& key, double fallback,
                   double min = -std::numeric_limits<double>::infinity(),
                   double max = std::numeric_limits<double>::infinity(),
                   const std::string& unit = "") const;
  /// A strictly positive finite number.
  double GetPositive(const std::string& key, double fallback, const std::string& unit = "") const;
  int GetInt(const std::string& key, int fallback, int min, int max) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;
  /// One of `choices`.
  std::string GetChoice(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;
  /// A list of exactly `size` finite numbers.
  Eigen::VectorXd GetVector(const std::string& key, const Eigen::VectorXd& fallback) const;

  /// The sub-mapping at `key` (an empty mapping if absent).
  ConfigReader Child(const std::string& key) const;
  /// The elements of the sequence at `key` (each must be a mapping).
  std::vector<ConfigReader> Sequence(const std::string& key) const;

  /// "a.b.key" for messages.
  std::string KeyPath(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  const std::string& source() const { return source_; }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node Get(const std::string& key) const;
  YAML::Node node_;
  std::string source_;
  std::string prefix_;
};

/// Levenshtein distance, for "did you mean" suggestions.
int EditDistance(const std::string& a, const std::string& b);
/// The element of `candidates` nearest to `word` ("" if none is close).
std::string NearestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace slung
