#include "config/gain_schedule_yaml.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& key,
                       const std::string& message) {
  throw std::runtime_error(source + ": " + (key.empty() ? "" : key + ": ") + message);
}

void CheckKeys(const YAML::Node& node, const std::vector<std::string>& allowed,
               const std::string& source, const std::string& where) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      Fail(source, where.empty() ? key : where + "." + key,
           "unknown key (expected one of: " + list + ")");
    }
  }
}

double ReadNonNegative(const YAML::Node& node, const std::string& source, const std::string& key) {
  if (!node || !node.IsScalar()) Fail(source, key, "expected a finite number >= 0");
  double v;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(source, key, "expected a finite number >= 0, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v) || v < 0.0) {
    Fail(source, key, "expected a finite number >= 0, got " + node.Scalar());
  }
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const YAML::Node& node, const std::string& source,
                                       const std::string& key) {
  const std::string expected =
      "expected a sequence of " + std::to_string(N) + " finite numbers >= 0";
  if (!node) Fail(source, key, "missing (" + expected + ")");
  if (!node.IsSequence() || node.size() != static_cast<size_t>(N)) Fail(source, key, expected);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    v(i) = ReadNonNegative(node[i], source, key + "[" + std::to_string(i) + "]");
  }
  return v;
}

std::unique_ptr<GainSchedule> FromNode(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap()) Fail(source, "", "expected a mapping with key 'type'");
  const YAML::Node type_node = root["type"];
  if (!type_node || !type_node.IsScalar()) Fail(source, "type", "missing (expected knots | paper)");
  const std::string type = type_node.as<std::string>();
  if (type == "paper") {
    CheckKeys(root, {"type"}, source, "");
    return std::make_unique<PaperGainSchedule>();
  }
  if (type != "knots") Fail(source, "type", "expected knots | paper, got '" + type + "'");
  CheckKeys(root, {"type", "interpolation", "knots"}, source, "");

  auto interpolation = KnotGainSchedule::Interpolation::kPiecewiseLinear;
  if (const YAML::Node n = root["interpolation"]) {
    const std::string s = n.IsScalar() ? n.as<std::string>() : "";
    if (s == "linear") {
      interpolation = KnotGainSchedule::Interpolation::kPiecewiseLinear;
    } else if (s == "monotone_cubic") {
      interpolation = KnotGainSchedule::Interpolation::kMonotoneCubic;
    } else {
      Fail(source, "interpolation", "expected linear | monotone_cubic, got '" + s + "'");
    }
  }
  const YAML::Node knots_node = root["knots"];
  if (!knots_node || !knots_node.IsSequence() || knots_node.size() == 0) {
    Fail(source, "knots", "expected a non-empty sequence of knots");
  }
  std::vector<GainKnot> knots;
  for (size_t i = 0; i < knots_node.size(); ++i) {
    const std::string where = "knots[" + std::to_string(i) + "]";
    const YAML::Node k = knots_node[i];
    if (!k.IsMap()) Fail(source, where, "expected a mapping {mass, kpq, kdq, kpl, kdl, km}");
    CheckKeys(k, {"mass", "kpq", "kdq", "kpl", "kdl", "km"}, source, where);
    GainKnot knot;
    if (!k["mass"]) Fail(source, where + ".mass", "missing (expected a finite number >= 0, kg)");
    knot.mass = ReadNonNegative(k["mass"], source, where + ".mass");
    if (!knots.empty() && !(knot.mass > knots.back().mass)) {
      Fail(source, where + ".mass",
           "knot masses must be strictly increasing (previous " +
               std::to_string(knots.back().mass) + ")");
    }
    knot.gains.kpq = ReadVector<3>(k["kpq"], source, where + ".kpq");
    knot.gains.kdq = ReadVector<3>(k["kdq"], source, where + ".kdq");
    knot.gains.kpl = ReadVector<2>(k["kpl"], source, where + ".kpl");
    knot.gains.kdl = ReadVector<2>(k["kdl"], source, where + ".kdl");
    if (!k["km"]) Fail(source, where + ".km", "missing (expected a finite number >= 0)");
    knot.gains.km = ReadNonNegative(k["km"], source, where + ".km");
    knots.push_back(knot);
  }
  return std::make_unique<KnotGainSchedule>(std::move(knots), interpolation);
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
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    Fail(source, "", std::string("invalid YAML: ") + e.what());
  }
  try {
    return FromNode(root, source);
  } catch (const std::invalid_argument& e) {
    Fail(source, "", e.what());
  } catch (const YAML::Exception& e) {
    Fail(source, "", std::string("unexpected YAML structure: ") + e.what());
  }
}

std::unique_ptr<GainSchedule> LoadGainSchedule(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "", "cannot open gain schedule file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseGainSchedule(ss.str(), path);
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
  const std::string text = EmitGainSchedule(schedule);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) Fail(path, "", "cannot write temporary file " + tmp);
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      Fail(path, "", "write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    Fail(path, "", "cannot rename temporary file: " + ec.message());
  }
}

}  // namespace slung
