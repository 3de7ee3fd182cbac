#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_error.h"

namespace slung {

/// Reads one YAML mapping of a configuration file with strict checking: every key must be
/// known (an unknown key is reported with the nearest valid one), every value must have the
/// right type and lie in its range. Errors read "FILE: key 'a.b': expected ..., got ...".
/// The YAML tree stays behind Node (config/internal/yaml_node.h, for config/ only), so that
/// yaml-cpp is private to the config layer.
class ConfigReader {
 public:
  struct Node;

  /// Parses `path`; throws ConfigError for a missing file or malformed YAML. `what` names
  /// the file in the message for a missing one ("cannot open the file").
  static ConfigReader Load(const std::string& path, const std::string& what = "the file");
  /// The bytes of the configuration file `path`; throws ConfigError naming `path` for a
  /// directory, a missing or unreadable file, or a read error.
  static std::string ReadText(const std::string& path, const std::string& what = "the file");

  /// Keys are names of at most kMaxKeyLength bytes with no control character: a longer or
  /// unprintable one would not survive being written back (yaml-cpp escapes control
  /// characters, and a plain key may not exceed 1024 characters).
  static constexpr size_t kMaxKeyLength = 128;
  static bool HasControlCharacter(const std::string& name);
  /// Parses YAML text (for tests and inline configs); `source` names it in messages.
  static ConfigReader Parse(const std::string& text, const std::string& source);

  ConfigReader(std::shared_ptr<const Node> node, std::string source, std::string prefix);

  /// Throws ConfigError if the mapping has a key outside `allowed`.
  void ExpectKeys(const std::vector<std::string>& allowed) const;
  bool Has(const std::string& key) const;
  /// The keys of the mapping, in file order.
  std::vector<std::string> Keys() const;
  /// The text of the scalar at `key`; "" if absent or not a scalar.
  std::string ScalarText(const std::string& key) const;
  /// Throws ConfigError "key 'k': missing (expected ...)" if `key` is absent.
  void Require(const std::string& key, const std::string& expected) const;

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
  /// A list of exactly `fallback.size()` finite numbers, each >= `min`; a bad entry is
  /// reported with its index in the key path ("knots[2].kdq[1]").
  Eigen::VectorXd GetVector(const std::string& key, const Eigen::VectorXd& fallback,
                            double min = -std::numeric_limits<double>::infinity()) const;
  /// A non-empty list of finite numbers in [min, max] (any length).
  std::vector<double> GetNumberList(const std::string& key, const std::vector<double>& fallback,
                                    double min, double max, const std::string& unit) const;
  /// A list of strings (empty if absent); `what` names an entry in messages ("file names").
  std::vector<std::string> GetStringList(const std::string& key, const std::string& what) const;

  /// The sub-mapping at `key` (an empty mapping if absent).
  ConfigReader Child(const std::string& key) const;
  /// The elements of the sequence at `key` (each must be a mapping).
  std::vector<ConfigReader> Sequence(const std::string& key) const;

  /// "a.b.key" for messages.
  std::string KeyPath(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  const std::string& source() const { return source_; }
  /// The YAML node (complete only inside config/, see Node).
  const Node& node() const { return *node_; }

 private:
  std::shared_ptr<const Node> node_;
  std::string source_;
  std::string prefix_;
};

/// The name directly under `section` ("" for the top level) on the dotted `path`
/// ("wind.turbulence.sigma" under "wind": "turbulence"), or "" if `path` is not below
/// `section`: how a key table's paths give the keys a section allows.
std::string_view ChildName(std::string_view path, std::string_view section);

/// Levenshtein distance, for "did you mean" suggestions.
int EditDistance(const std::string& a, const std::string& b);
/// The element of `candidates` nearest to `word` ("" if none is close).
std::string NearestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace slung
