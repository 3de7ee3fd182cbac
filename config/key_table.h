#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "config/config_reader.h"

namespace slung {

/// One key of a configuration file of struct `Config` (a scenario, a design): what the docs
/// list for it and, for a value of one of the common kinds, how it is read, checked and
/// written. An optional section (kSection: a scenario's `rotors`, `wind`, `measurement`) is
/// switched on by its presence; its keys are read only then and written only while it is on.
/// Keys with their own reading logic (lists, files, derived output) have kind kCustom: the
/// table still holds their name, default and doc, and `read`/`write` when the key is read whole.
template <class Config>
struct ConfigKey {
  enum class Kind { kNumber, kPositive, kBool, kVector, kInt, kChoice, kCustom, kSection };
  const char* path;                      ///< dotted key, "vehicle.quadrotor_mass"
  Kind kind;                             ///< how the key is read
  double min = 0.0;                      ///< kNumber, kInt: range
  double max = 0.0;                      ///< kNumber, kInt: range
  const char* default_text = "";         ///< as the docs show it
  const char* unit = "";                 ///< SI unit, also used in messages
  const char* description = "";          ///< where the default comes from / what the key does
  double& (*number)(Config&) = nullptr;  ///< kNumber, kPositive
  bool& (*flag)(Config&) = nullptr;      ///< kBool; kSection: whether the section is on
  double* (*vector)(Config&) = nullptr;  ///< kVector: the first of `size` entries
  int size = 0;                          ///< kVector
  long& (*integer)(Config&) = nullptr;   ///< kInt
  /// kChoice: the names, in the order of the enum's values.
  const std::vector<std::string>& (*choices)() = nullptr;
  int (*get_choice)(const Config&) = nullptr;  ///< kChoice: the enum value as an index
  void (*set_choice)(Config&, int) = nullptr;  ///< kChoice
  /// kCustom, optional: reads the key from the reader of its section.
  void (*read)(const ConfigReader&, const std::string& base, Config*) = nullptr;
  /// kCustom, kSection, optional: writes the key (or derived output) into the root object.
  void (*write)(const Config&, nlohmann::json*) = nullptr;
  /// Optional: a check of the value once its section is read; fails through the section's
  /// reader at `leaf` (the key's last name).
  void (*check)(const ConfigReader& section, const std::string& leaf, const Config&) = nullptr;
  /// kNumber, kPositive, optional: the value when the key is absent, from keys read before it
  /// (otherwise the Config's default).
  double (*fallback)(const Config&) = nullptr;
  /// Optional: whether the key is used, given the other keys; a key that is not is refused
  /// with `unused_message` and not written.
  bool (*applies)(const Config&) = nullptr;
  const char* unused_message = "";
};

/// The keys of one file format, in the order of its docs page.
template <class Config>
using KeyTable = std::vector<ConfigKey<Config>>;

/// The direct child names of `section` among the table's keys ("" for the top level).
template <class Config>
std::vector<std::string> SectionKeys(const KeyTable<Config>& table, const std::string& section);

/// Reads the keys of the common kinds whose section (path without the last name) is `section`
/// from `r` (the reader of that section) into `c`; absent keys keep their value in `c`. Then
/// reads the optional sections present in `r` (whole, with their sub-sections), calls the
/// `read` of the section's custom keys, and runs the checks, in table order; `base` is the
/// directory relative file names are resolved against.
template <class Config>
void ReadKeys(const KeyTable<Config>& table, const ConfigReader& r, const std::string& section,
              const std::string& base, Config* c);

/// ExpectKeys(SectionKeys(section)), then ReadKeys: a section all of whose keys are in the table.
template <class Config>
void ReadSection(const KeyTable<Config>& table, const ConfigReader& r, const std::string& section,
                 const std::string& base, Config* c);

/// Writes every key of `c` into `j`: the custom keys' `write`, then each key of a common kind
/// at its path; keys that do not apply and keys of optional sections that are off are left out.
template <class Config>
void WriteKeys(const KeyTable<Config>& table, const Config& c, nlohmann::json* j);

/// Builders of table rows, named after their kind.
namespace key {

template <class Config>
ConfigKey<Config> Number(const char* path, double min, double max, const char* default_text,
                         const char* unit, const char* description, double& (*number)(Config&)) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kNumber,
          .min = min,
          .max = max,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .number = number};
}

template <class Config>
ConfigKey<Config> Positive(const char* path, const char* default_text, const char* unit,
                           const char* description, double& (*number)(Config&)) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kPositive,
          .max = std::numeric_limits<double>::infinity(),
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .number = number};
}

template <class Config>
ConfigKey<Config> Flag(const char* path, const char* default_text, const char* description,
                       bool& (*flag)(Config&)) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kBool,
          .default_text = default_text,
          .description = description,
          .flag = flag};
}

template <class Config>
ConfigKey<Config> Vector(const char* path, int size, const char* default_text, const char* unit,
                         const char* description, double* (*vector)(Config&)) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kVector,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .vector = vector,
          .size = size};
}

template <class Config>
ConfigKey<Config> Int(const char* path, double min, double max, const char* default_text,
                      const char* description, long& (*integer)(Config&)) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kInt,
          .min = min,
          .max = max,
          .default_text = default_text,
          .description = description,
          .integer = integer};
}

/// `choices` lists the names in the order of the enum that get/set convert to an index.
template <class Config>
ConfigKey<Config> Choice(const char* path, const char* default_text, const char* description,
                         const std::vector<std::string>& (*choices)(), int (*get)(const Config&),
                         void (*set)(Config&, int)) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kChoice,
          .default_text = default_text,
          .description = description,
          .choices = choices,
          .get_choice = get,
          .set_choice = set};
}

/// Without `read`/`write` the key is read and written by the one of its section that has them.
template <class Config>
ConfigKey<Config> Custom(const char* path, const char* default_text, const char* unit,
                         const char* description,
                         void (*read)(const ConfigReader&, const std::string&, Config*) = nullptr,
                         void (*write)(const Config&, nlohmann::json*) = nullptr) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kCustom,
          .default_text = default_text,
          .unit = unit,
          .description = description,
          .read = read,
          .write = write};
}

/// An optional section, on while present in the file; `write` adds derived output beside its
/// keys.
template <class Config>
ConfigKey<Config> Section(const char* path, const char* default_text, const char* description,
                          bool& (*on)(Config&),
                          void (*write)(const Config&, nlohmann::json*) = nullptr) {
  return {.path = path,
          .kind = ConfigKey<Config>::Kind::kSection,
          .default_text = default_text,
          .description = description,
          .flag = on,
          .write = write};
}

/// `k` with a check run after its section is read.
template <class Config>
ConfigKey<Config> Checked(
    ConfigKey<Config> k,
    std::type_identity_t<void (*)(const ConfigReader&, const std::string&, const Config&)> check) {
  k.check = check;
  return k;
}

/// `k` (kPositive) with a plausibility limit: larger values are refused.
template <class Config>
ConfigKey<Config> AtMost(ConfigKey<Config> k, double max) {
  k.max = max;
  return k;
}

/// `k`'s allowed values as the docs show them ("(0, 100]", "[0, 1]", "≥ 0"; "" for any).
template <class Config>
std::string RangeText(const ConfigKey<Config>& k);

/// `k` whose default, when absent, is derived from keys read before it.
template <class Config>
ConfigKey<Config> Derived(ConfigKey<Config> k,
                          std::type_identity_t<double (*)(const Config&)> fallback) {
  k.fallback = fallback;
  return k;
}

/// `k` used only where `applies` holds; elsewhere it is refused with `message`, not written.
template <class Config>
ConfigKey<Config> UsedIf(ConfigKey<Config> k, std::type_identity_t<bool (*)(const Config&)> applies,
                         const char* message) {
  k.applies = applies;
  k.unused_message = message;
  return k;
}

}  // namespace key
}  // namespace slung
