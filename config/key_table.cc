#include "config/key_table.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "config/design_config.h"
#include "config/scenario.h"

namespace slung {
namespace {

// Whether `path` is a direct key of `section` ("" for the top level). Without building the
// section's name: a scenario is read section by section, each pass over the whole table.
bool InSection(const char* path, const std::string& section) {
  const std::string_view p(path);
  const size_t dot = p.rfind('.');
  return dot == std::string_view::npos ? section.empty() : p.substr(0, dot) == section;
}

std::string LeafOf(const std::string& path) { return path.substr(path.rfind('.') + 1); }

std::string Text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Reads and checks one key of a common kind; the table's rows stay free of reader calls.
template <class Config>
class Keys {
 public:
  using Key = ConfigKey<Config>;
  using Kind = typename Key::Kind;

  Keys(const KeyTable<Config>& table, const std::string& base) : table_(table), base_(base) {}

  void Read(const ConfigReader& r, const std::string& section, Config* c) const {
    ReadValues(r, section, c);
    CheckValues(r, section, *c);
  }

  void Write(const Config& config, nlohmann::json* j) const {
    // The accessors take a mutable config; writing reads only, from a copy.
    Config c = config;
    for (const Key& k : table_) {
      if (k.write != nullptr && Written(k, c)) k.write(config, j);
    }
    for (const Key& k : table_) {
      if (k.kind != Kind::kCustom && k.kind != Kind::kSection && Written(k, c)) {
        WritePlain(k, c, j);
      }
    }
  }

 private:
  static void ReadPlain(const Key& k, const ConfigReader& r, Config* c) {
    const std::string leaf = LeafOf(k.path);
    switch (k.kind) {
      case Kind::kNumber:
      case Kind::kPositive: {
        const double fallback = k.fallback != nullptr ? k.fallback(*c) : k.number(*c);
        k.number(*c) = k.kind == Kind::kPositive
                           ? r.GetPositive(leaf, fallback, k.unit)
                           : r.GetDouble(leaf, fallback, k.min, k.max, k.unit);
        if (k.kind == Kind::kPositive && k.number(*c) > k.max) {
          r.Fail(leaf, "expected a positive number at most " + Text(k.max) +
                           (*k.unit ? std::string(" ") + k.unit : "") +
                           " (a plausibility limit, docs/scenarios.md), got " + r.ScalarText(leaf));
        }
        break;
      }
      case Kind::kBool:
        k.flag(*c) = r.GetBool(leaf, k.flag(*c));
        break;
      case Kind::kVector: {
        double* data = k.vector(*c);
        const Eigen::VectorXd v = r.GetVector(leaf, Eigen::Map<Eigen::VectorXd>(data, k.size));
        Eigen::Map<Eigen::VectorXd>(data, k.size) = v;
        break;
      }
      case Kind::kInt:
        k.integer(*c) = r.GetInt(leaf, static_cast<int>(k.integer(*c)), static_cast<int>(k.min),
                                 static_cast<int>(k.max));
        break;
      case Kind::kChoice: {
        const std::vector<std::string>& names = k.choices();
        const std::string name = r.GetChoice(leaf, names[k.get_choice(*c)], names);
        k.set_choice(*c,
                     static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin()));
        break;
      }
      case Kind::kCustom:
      case Kind::kSection:
        break;
    }
  }

  static void WritePlain(const Key& k, Config& c, nlohmann::json* j) {
    std::string pointer = std::string("/") + k.path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    nlohmann::json& slot = (*j)[nlohmann::json::json_pointer(pointer)];
    switch (k.kind) {
      case Kind::kNumber:
      case Kind::kPositive:
        slot = k.number(c);
        break;
      case Kind::kBool:
        slot = k.flag(c);
        break;
      case Kind::kVector: {
        const double* data = k.vector(c);
        slot = std::vector<double>(data, data + k.size);
        break;
      }
      case Kind::kInt:
        slot = k.integer(c);
        break;
      case Kind::kChoice:
        slot = k.choices()[k.get_choice(c)];
        break;
      case Kind::kCustom:
      case Kind::kSection:
        break;
    }
  }

  bool IsKey(const std::string& path) const {
    return std::any_of(table_.begin(), table_.end(), [&](const Key& k) { return path == k.path; });
  }

  // The sub-sections of `section` that are no key themselves (wind.turbulence).
  std::vector<std::string> Containers(const std::string& section) const {
    std::vector<std::string> names;
    for (const std::string& name : SectionKeys(table_, section)) {
      if (!IsKey(section + "." + name)) names.push_back(name);
    }
    return names;
  }

  // An optional section's subtree, whole.
  void ReadSubtree(const ConfigReader& r, const std::string& section, Config* c) const {
    r.ExpectKeys(SectionKeys(table_, section));
    ReadValues(r, section, c);
    for (const std::string& name : Containers(section)) {
      ReadSubtree(r.Child(name), section + "." + name, c);
    }
  }

  void CheckSubtree(const ConfigReader& r, const std::string& section, const Config& c) const {
    CheckValues(r, section, c);
    for (const std::string& name : Containers(section)) {
      CheckSubtree(r.Child(name), section + "." + name, c);
    }
  }

  // The keys of `section`: the common kinds, the optional sections present (whole), the custom
  // reads, in that order, since a custom key may depend on the others.
  void ReadValues(const ConfigReader& r, const std::string& section, Config* c) const {
    for (const Key& k : table_) {
      if (k.kind != Kind::kCustom && InSection(k.path, section)) ReadPlain(k, r, c);
    }
    for (const Key& k : table_) {
      if (k.kind != Kind::kSection || !InSection(k.path, section) || !r.Has(LeafOf(k.path))) {
        continue;
      }
      k.flag(*c) = true;
      ReadSubtree(r.Child(LeafOf(k.path)), k.path, c);
    }
    for (const Key& k : table_) {
      if (k.read != nullptr && InSection(k.path, section)) k.read(r, base_, c);
    }
  }

  // Once every value of `section` (and of its optional sections) is read: the keys that do not
  // apply, then the checks, then the optional sections' own.
  void CheckValues(const ConfigReader& r, const std::string& section, const Config& c) const {
    for (const Key& k : table_) {
      if (!InSection(k.path, section)) continue;
      const std::string leaf = LeafOf(k.path);
      if (k.applies != nullptr && !k.applies(c) && r.Has(leaf)) r.Fail(leaf, k.unused_message);
      if (k.check != nullptr) k.check(r, leaf, c);
    }
    for (const Key& k : table_) {
      if (k.kind == Kind::kSection && InSection(k.path, section) && r.Has(LeafOf(k.path))) {
        CheckSubtree(r.Child(LeafOf(k.path)), k.path, c);
      }
    }
  }

  // Whether `k` is written: used, and outside every optional section that is off.
  bool Written(const Key& k, Config& c) const {
    if (k.applies != nullptr && !k.applies(c)) return false;
    const std::string path = k.path;
    for (const Key& section : table_) {
      if (section.kind != Kind::kSection || section.flag(c)) continue;
      const std::string prefix = section.path;
      if (path == prefix || path.rfind(prefix + ".", 0) == 0) return false;
    }
    return true;
  }

  const KeyTable<Config>& table_;
  const std::string base_;
};

}  // namespace

template <class Config>
std::string key::RangeText(const ConfigKey<Config>& k) {
  using Kind = typename ConfigKey<Config>::Kind;
  switch (k.kind) {
    case Kind::kPositive:
      return std::isinf(k.max) ? "> 0" : "(0, " + Text(k.max) + "]";
    case Kind::kNumber:
    case Kind::kInt:
      if (std::isinf(k.min) && std::isinf(k.max)) return "";
      if (std::isinf(k.max)) return "≥ " + Text(k.min);
      return "[" + Text(k.min) + ", " + Text(k.max) + "]";
    default:
      return "";
  }
}

template <class Config>
std::vector<std::string> SectionKeys(const KeyTable<Config>& table, const std::string& section) {
  // In order of first appearance, without copying the table's paths.
  std::vector<std::string> names;
  for (const ConfigKey<Config>& k : table) {
    const std::string_view name = ChildName(k.path, section);
    if (name.empty()) continue;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.emplace_back(name);
  }
  return names;
}

template <class Config>
void ReadKeys(const KeyTable<Config>& table, const ConfigReader& r, const std::string& section,
              const std::string& base, Config* c) {
  Keys<Config>(table, base).Read(r, section, c);
}

template <class Config>
void ReadSection(const KeyTable<Config>& table, const ConfigReader& r, const std::string& section,
                 const std::string& base, Config* c) {
  r.ExpectKeys(SectionKeys(table, section));
  ReadKeys(table, r, section, base, c);
}

template <class Config>
void WriteKeys(const KeyTable<Config>& table, const Config& c, nlohmann::json* j) {
  Keys<Config>(table, "").Write(c, j);
}

#define SLUNG_INSTANTIATE_KEY_TABLE(Config)                                                   \
  template std::vector<std::string> SectionKeys(const KeyTable<Config>&, const std::string&); \
  template void ReadKeys(const KeyTable<Config>&, const ConfigReader&, const std::string&,    \
                         const std::string&, Config*);                                        \
  template void ReadSection(const KeyTable<Config>&, const ConfigReader&, const std::string&, \
                            const std::string&, Config*);                                     \
  template void WriteKeys(const KeyTable<Config>&, const Config&, nlohmann::json*);           \
  template std::string key::RangeText(const ConfigKey<Config>&);

SLUNG_INSTANTIATE_KEY_TABLE(Scenario)
SLUNG_INSTANTIATE_KEY_TABLE(DesignConfig)

}  // namespace slung
