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

template <int N>
Eigen::Matrix<double, N, 1> GetGains(const ConfigReader& k, const std::string& key) {
  k.Require(key, "a list of " + std::to_string(N) + " finite numbers >= 0");
  return k.GetVector(key, Eigen::Matrix<double, N, 1>::Zero(), 0.0);
}

GainKnot ReadKnot(const ConfigReader& k) {
  k.ExpectKeys({"mass", "kpq", "kdq", "kpl", "kdl", "km"});
  GainKnot knot;
  k.Require("mass", "a finite number >= 0, kg");
  knot.mass = k.GetDouble("mass", 0.0, 0.0, kInf, "kg");
  knot.gains.kpq = GetGains<3>(k, "kpq");
  knot.gains.kdq = GetGains<3>(k, "kdq");
  knot.gains.kpl = GetGains<2>(k, "kpl");
  knot.gains.kdl = GetGains<2>(k, "kdl");
  k.Require("km", "a finite number >= 0, kg s/m");
  knot.gains.km = k.GetDouble("km", 0.0, 0.0, kInf, "kg s/m");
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

template <class V>
void EmitVector(YAML::Emitter* out, const char* key, const V& v) {
  *out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < v.size(); ++i) *out << v(i);
  *out << YAML::EndSeq;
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
    for (const GainKnot& knot : k->knots()) {
      out << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "mass" << YAML::Value << knot.mass;
      EmitVector(&out, "kpq", knot.gains.kpq);
      EmitVector(&out, "kdq", knot.gains.kdq);
      EmitVector(&out, "kpl", knot.gains.kpl);
      EmitVector(&out, "kdl", knot.gains.kdl);
      out << YAML::Key << "km" << YAML::Value << knot.gains.km;
      out << YAML::EndMap;
    }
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
