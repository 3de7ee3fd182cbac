#include "config/gain_schedule_yaml.h"

#include <yaml-cpp/yaml.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "common/atomic_file.h"
#include "config/config_reader.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One of `choices`, with the choices written "a | b" as in the schema comment.
std::string GetAlternative(const ConfigReader& r, const std::string& key,
                           const std::string& fallback, const std::vector<std::string>& choices) {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : " | ") + c;
  if (fallback.empty()) r.Require(key, list);
  const std::string value = r.GetString(key, fallback);
  for (const std::string& c : choices) {
    if (c == value) return value;
  }
  const std::string nearest = NearestMatch(value, choices);
  r.Fail(key, "expected " + list + ", got '" + value + "'" +
                  (nearest.empty() ? "" : "; did you mean '" + nearest + "'?"));
}

// The keys of one knot, read, checked and written from this one table. size 0: a scalar.
struct KnotKey {
  const char* name;
  int size;
  const char* unit;
  double* (*value)(GainKnot&);
};

const std::vector<KnotKey>& KnotKeys() {
  static const std::vector<KnotKey> keys = {
      {"mass", 0, "kg", [](GainKnot& k) { return &k.mass; }},
      {"kpq", 3, "1/s^2", [](GainKnot& k) { return k.gains.kpq.data(); }},
      {"kdq", 3, "1/s", [](GainKnot& k) { return k.gains.kdq.data(); }},
      {"kpl", 2, "1/s^2", [](GainKnot& k) { return k.gains.kpl.data(); }},
      {"kdl", 2, "1/s", [](GainKnot& k) { return k.gains.kdl.data(); }},
      {"km", 0, "kg s/m", [](GainKnot& k) { return &k.gains.km; }},
  };
  return keys;
}

GainKnot ReadKnot(const ConfigReader& k) {
  std::vector<std::string> names;
  for (const KnotKey& key : KnotKeys()) names.emplace_back(key.name);
  k.ExpectKeys(names);
  GainKnot knot;
  for (const KnotKey& key : KnotKeys()) {
    double* value = key.value(knot);
    if (key.size == 0) {
      k.Require(key.name, std::string("a finite number >= 0, ") + key.unit);
      *value = k.GetDouble(key.name, 0.0, 0.0, kInf, key.unit);
      continue;
    }
    k.Require(key.name, "a list of " + std::to_string(key.size) + " finite numbers >= 0");
    Eigen::Map<Eigen::VectorXd>(value, key.size) =
        k.GetVector(key.name, Eigen::VectorXd::Zero(key.size), 0.0);
  }
  return knot;
}

std::unique_ptr<GainSchedule> Read(const ConfigReader& root) {
  const std::string type = GetAlternative(root, "type", "", {"knots", "paper"});
  if (type == "paper") {
    root.ExpectKeys({"type"});
    return std::make_unique<PaperGainSchedule>();
  }
  root.ExpectKeys({"type", "interpolation", "knots"});
  const auto interpolation =
      GetAlternative(root, "interpolation", "linear", {"linear", "monotone_cubic"}) == "linear"
          ? KnotGainSchedule::Interpolation::kPiecewiseLinear
          : KnotGainSchedule::Interpolation::kMonotoneCubic;
  const std::vector<ConfigReader> entries = root.Sequence("knots");
  if (entries.empty()) root.Fail("knots", "expected a non-empty sequence of knots");
  std::vector<GainKnot> knots;
  for (const ConfigReader& k : entries) {
    knots.push_back(ReadKnot(k));
    if (knots.size() > 1 && !(knots.back().mass > knots[knots.size() - 2].mass)) {
      k.Fail("mass", "knot masses must be strictly increasing (previous " +
                         std::to_string(knots[knots.size() - 2].mass) + ")");
    }
  }
  try {
    return std::make_unique<KnotGainSchedule>(std::move(knots), interpolation);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.source() + ": " + e.what());
  }
}

void EmitKnot(YAML::Emitter* out, GainKnot knot) {
  *out << YAML::Flow << YAML::BeginMap;
  for (const KnotKey& key : KnotKeys()) {
    const double* value = key.value(knot);
    *out << YAML::Key << key.name << YAML::Value;
    if (key.size == 0) {
      *out << *value;
      continue;
    }
    *out << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < key.size; ++i) *out << value[i];
    *out << YAML::EndSeq;
  }
  *out << YAML::EndMap;
}

}  // namespace

std::unique_ptr<GainSchedule> ParseGainSchedule(const std::string& yaml_text,
                                                const std::string& source) {
  return Read(ConfigReader::Parse(yaml_text, source));
}

std::unique_ptr<GainSchedule> LoadGainSchedule(const std::string& path) {
  return Read(ConfigReader::Load(path, "gain schedule file"));
}

std::string EmitGainSchedule(const GainSchedule& schedule) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  if (dynamic_cast<const PaperGainSchedule*>(&schedule) != nullptr) {
    out << YAML::Key << "type" << YAML::Value << "paper";
  } else if (const auto* k = dynamic_cast<const KnotGainSchedule*>(&schedule)) {
    out << YAML::Key << "type" << YAML::Value << "knots";
    out << YAML::Key << "interpolation" << YAML::Value
        << (k->interpolation() == KnotGainSchedule::Interpolation::kPiecewiseLinear
                ? "linear"
                : "monotone_cubic");
    out << YAML::Key << "knots" << YAML::Value << YAML::BeginSeq;
    for (const GainKnot& knot : k->knots()) EmitKnot(&out, knot);
    out << YAML::EndSeq;
  } else {
    throw std::invalid_argument("EmitGainSchedule: cannot write a '" + schedule.description() +
                                "' schedule; sample it with KnotGainSchedule::Sample first");
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void SaveGainSchedule(const GainSchedule& schedule, const std::string& path) {
  WriteFileAtomically(path, EmitGainSchedule(schedule));
}

}  // namespace slung
