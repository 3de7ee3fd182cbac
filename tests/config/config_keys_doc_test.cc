// The key tables of docs/scenarios.md, docs/design.md and docs/sweeps.md are the ones the readers'
// key tables generate, and the defaults the scenario table documents are the ones Scenario has.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "config/design_config.h"
#include "config/scenario.h"
#include "config/scenario_keys.h"
#include "config/sweep_config.h"
#include "slung_source_paths.h"

namespace slung {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The table of `markdown` starting at `header` up to the first line that is not a table row.
std::string TableAt(const std::string& markdown, const std::string& header) {
  const size_t start = markdown.find(header);
  if (start == std::string::npos) return "";
  size_t end = start;
  while (end < markdown.size() && markdown[end] == '|') {
    end = markdown.find('\n', end);
    end = end == std::string::npos ? markdown.size() : end + 1;
  }
  return markdown.substr(start, end - start);
}

// Checks the table of docs/`doc` against `expected`; on a difference writes the generated
// table to the build directory, to paste into the page.
void ExpectDocTable(const std::string& doc, const std::string& expected) {
  const std::string header = expected.substr(0, expected.find('\n') + 1);
  const std::string table =
      TableAt(ReadText(std::string(SLUNG_SOURCE_DIR) + "/docs/" + doc), header);
  const std::string generated = std::string(SLUNG_BINARY_DIR) + "/" + doc;
  if (table != expected) std::ofstream(generated) << expected;
  EXPECT_EQ(table, expected) << "docs/" << doc << "'s key table differs from the reader's key "
                             << "table; the generated one is in " << generated;
}

TEST(ScenarioKeysDocTest, DocsTableIsTheGeneratedOne) {
  ExpectDocTable("scenarios.md", ScenarioKeysMarkdown());
}

TEST(DesignKeysDocTest, DocsTableIsTheGeneratedOne) {
  ExpectDocTable("design.md", DesignKeysMarkdown());
}

TEST(SweepKeysDocTest, DocsTableIsTheGeneratedOne) {
  ExpectDocTable("sweeps.md", SweepKeysMarkdown());
}

// `x` as the docs write it: the shortest decimal.
std::string Text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// The leading number of `text`, or of each entry of "[a, b, c]".
std::vector<double> Numbers(const std::string& text) {
  std::vector<double> values;
  const char* p = text.c_str() + (text[0] == '[' ? 1 : 0);
  while (*p != '\0' && *p != ']') {
    char* end = nullptr;
    values.push_back(std::strtod(p, &end));
    if (end == p) break;
    p = end;
    while (*p == ',' || *p == ' ') ++p;
    if (text[0] != '[') break;
  }
  return values;
}

// The flow-style YAML around a dotted `path`: "a: {b: {" and "}}" for "a.b.c", and "c".
struct Nested {
  std::string open, close, leaf;
};
Nested Nest(const std::string& path) {
  Nested n;
  size_t start = 0;
  for (size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
    n.open += path.substr(start, dot - start) + ": {";
    n.close += "}";
    start = dot + 1;
  }
  n.leaf = path.substr(start);
  return n;
}

// The defaults `table` documents are those of a default-constructed Config; returns the
// number of keys of the common kinds checked.
template <class Config>
int ExpectDocumentedDefaults(const KeyTable<Config>& table) {
  using Kind = typename ConfigKey<Config>::Kind;
  int plain = 0;
  for (const ConfigKey<Config>& k : table) {
    Config s;
    switch (k.kind) {
      case Kind::kNumber:
      case Kind::kPositive:
        // A derived default is a formula in the docs (wind.turbulence.airspeed).
        if (k.fallback != nullptr) continue;
        // An unbounded default (constraints.moving_estimate.max_rate) is shown as ∞.
        if (std::isinf(k.number(s))) {
          EXPECT_THAT(std::string(k.default_text), ::testing::StartsWith("∞")) << k.path;
          break;
        }
        EXPECT_THAT(Numbers(k.default_text), ::testing::ElementsAre(k.number(s))) << k.path;
        break;
      case Kind::kBool:
        EXPECT_EQ(std::string(k.default_text), k.flag(s) ? "true" : "false") << k.path;
        break;
      case Kind::kVector: {
        const double* v = k.vector(s);
        EXPECT_EQ(Numbers(k.default_text), std::vector<double>(v, v + k.size)) << k.path;
        break;
      }
      case Kind::kInt:
        EXPECT_THAT(Numbers(k.default_text),
                    ::testing::ElementsAre(static_cast<double>(k.integer(s))))
            << k.path;
        break;
      case Kind::kChoice:
        EXPECT_EQ(std::string(k.default_text), "`" + k.choices()[k.get_choice(s)] + "`") << k.path;
        break;
      case Kind::kSection:
        EXPECT_FALSE(k.flag(s)) << k.path << ": an optional section is off by default";
        EXPECT_THAT(std::string(k.default_text), ::testing::StartsWith("absent")) << k.path;
        continue;
      case Kind::kCustom:
        continue;
    }
    ++plain;
  }
  return plain;
}

TEST(ScenarioKeysDocTest, DocumentedDefaultsAreTheScenarioDefaults) {
  EXPECT_GT(ExpectDocumentedDefaults(ScenarioKeys()), 50);
}

TEST(DesignKeysDocTest, DocumentedDefaultsAreTheDesignDefaults) {
  EXPECT_GT(ExpectDocumentedDefaults(DesignKeys()), 20);
  // The gain ranges are custom keys ({min, max, initial} or {fixed}): their documented text.
  const DesignConfig c;
  for (int i = 0; i < kNumKnotGains; ++i) {
    const GainRange& g = c.gains[i];
    const std::string text =
        "min " + Text(g.min) + ", max " + Text(g.max) + ", initial " + Text(g.initial);
    bool found = false;
    for (const DesignKey& k : DesignKeys()) {
      if (k.path == std::string("parametrisation.gains.") + kKnotGainNames[i]) {
        EXPECT_EQ(k.default_text, text) << k.path;
        found = true;
      }
    }
    EXPECT_TRUE(found) << kKnotGainNames[i];
  }
  EXPECT_TRUE(c.km.fixed);
  EXPECT_EQ(c.km.initial, 1.0 / 3.0);
}

// Design keys of the common kinds read what the file says (a non-default value each).
TEST(DesignKeysDocTest, EveryPlainKeyIsRead) {
  const std::string scenario =
      std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-p2p-1kg.yaml";
  int checked = 0;
  for (const DesignKey& k : DesignKeys()) {
    using Kind = DesignKey::Kind;
    if (k.kind == Kind::kCustom || k.kind == Kind::kSection) continue;
    const std::string path = k.path;
    const auto [yaml, close, leaf] = Nest(path);
    const std::string value = k.kind == Kind::kBool     ? "false"
                              : k.kind == Kind::kInt    ? "7"
                              : k.kind == Kind::kChoice ? k.choices().front()
                                                        : "0.0123";
    // Every design needs objective.scenarios; start: smooth needs the smooth stage.
    const std::string scenarios = "scenarios: [" + scenario + "]";
    std::string text;
    if (path.rfind("objective.", 0) == 0) {
      text = "objective: {" + scenarios + ", " + yaml.substr(std::string("objective: {").size());
    } else {
      text = "objective: {" + scenarios + "}\n" + yaml;
    }
    if (path == "smooth_stage.enabled") text = "start: initial\n" + text;
    // Keys beside the one under test that their section needs.
    std::string beside;
    if (path.rfind("constraints.reference.", 0) == 0) {
      beside =
          "schedule: " + std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/paper-table2.yaml, ";
    }
    if (path == "constraints.model_uncertainty.cable_length.max") beside = "min: 0.001, ";
    DesignConfig c =
        ParseDesignConfig(text + beside + leaf + ": " + value + close + "\n", "key.yaml");
    DesignConfig defaults;
    switch (k.kind) {
      case Kind::kNumber:
      case Kind::kPositive:
        EXPECT_EQ(k.number(c), 0.0123) << path;
        break;
      case Kind::kBool:
        EXPECT_FALSE(k.flag(c)) << path;
        break;
      case Kind::kInt:
        EXPECT_EQ(k.integer(c), 7) << path;
        break;
      case Kind::kChoice:
        EXPECT_EQ(k.get_choice(c), 0) << path;
        EXPECT_NE(k.get_choice(defaults), 0) << path << ": the test needs a non-default value";
        break;
      default:
        break;
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(ScenarioKeysDocTest, EveryPlainKeyIsReadAndWritten) {
  // Set each plain key to a non-default value: the reader takes it and summary.json shows it.
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.kind == ScenarioKey::Kind::kCustom || k.kind == ScenarioKey::Kind::kSection) continue;
    const std::string path = k.path;
    auto [yaml, close, leaf] = Nest(path);
    // A choice takes its last name (never the default); a value is the JSON it is written as.
    std::string value = k.kind == ScenarioKey::Kind::kBool     ? "false"
                        : k.kind == ScenarioKey::Kind::kInt    ? "7"
                        : k.kind == ScenarioKey::Kind::kChoice ? "\"" + k.choices().back() + "\""
                        : k.kind != ScenarioKey::Kind::kVector
                            ? "0.0123"
                            : (k.size == 2 ? "[0.01, 0.02]" : "[0.01, 0.02, 0.03]");
    // Other keys the chosen value needs: minimum_jerk needs waypoints, smc a schedule design.
    // The kalman swing estimator's keys need it, and it needs a swing-angle noise.
    std::string extra;
    if (path == "trajectory.type") {
      extra = ", waypoints: [{time: 0, position: [0, 0, 0]}, {time: 1, position: [1, 0, 0]}]";
    }
    if (path == "simulation.max_log_rows") extra = ", log_period: 10";  // 3 rows
    if (path.rfind("measurement.swing_estimator.", 0) == 0) {
      if (path != "measurement.swing_estimator.type") extra = ", type: kalman";
      yaml = "measurement: {noise: {swing: 0.01}, swing_estimator: {";
    }
    // The disturbance-adaptive controller's keys need its type.
    if (path.rfind("controller.disturbance.", 0) == 0) {
      yaml = "controller: {type: disturbance_adaptive, disturbance: {";
    }
    if (path == "controller.drag_compensation" || path == "controller.swing_reference") {
      yaml = "controller: {type: disturbance_adaptive, ";
    }
    const Scenario s = ParseScenario(yaml + leaf + ": " + value + extra + close + "\n", "key.yaml");
    std::string pointer = "/" + path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    EXPECT_EQ(ScenarioToJson(s)[nlohmann::json::json_pointer(pointer)],
              nlohmann::json::parse(value))
        << path;
  }
}

}  // namespace
}  // namespace slung
