// The key tables of docs/scenarios.md, docs/design.md and docs/sweeps.md are the ones the readers'
// key tables generate, and the defaults the scenario table documents are the ones Scenario has.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "config/design_config.h"
#include "config/scenario.h"
#include "config/scenario_keys.h"
#include "config/sweep_config.h"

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

TEST(ScenarioKeysDocTest, DocumentedDefaultsAreTheScenarioDefaults) {
  int plain = 0;
  for (const ScenarioKey& k : ScenarioKeys()) {
    Scenario s;
    switch (k.kind) {
      case ScenarioKey::Kind::kNumber:
      case ScenarioKey::Kind::kPositive:
        EXPECT_THAT(Numbers(k.default_text), ::testing::ElementsAre(k.number(s))) << k.path;
        break;
      case ScenarioKey::Kind::kBool:
        EXPECT_EQ(std::string(k.default_text), k.flag(s) ? "true" : "false") << k.path;
        break;
      case ScenarioKey::Kind::kVector: {
        const double* v = k.vector(s);
        EXPECT_EQ(Numbers(k.default_text), std::vector<double>(v, v + k.size)) << k.path;
        break;
      }
      case ScenarioKey::Kind::kInt:
        EXPECT_THAT(Numbers(k.default_text),
                    ::testing::ElementsAre(static_cast<double>(k.integer(s))))
            << k.path;
        break;
      case ScenarioKey::Kind::kChoice:
        EXPECT_EQ(std::string(k.default_text), "`" + k.choices()[k.get_choice(s)] + "`") << k.path;
        break;
      case ScenarioKey::Kind::kCustom:
        continue;
    }
    ++plain;
  }
  EXPECT_GT(plain, 20);
}

TEST(ScenarioKeysDocTest, EveryPlainKeyIsReadAndWritten) {
  // Set each plain key to a non-default value: the reader takes it and summary.json shows it.
  for (const ScenarioKey& k : ScenarioKeys()) {
    if (k.kind == ScenarioKey::Kind::kCustom) continue;
    const std::string path = k.path;
    std::string yaml, close;
    size_t start = 0;
    for (size_t dot = path.find('.'); dot != std::string::npos; dot = path.find('.', start)) {
      yaml += path.substr(start, dot - start) + ": {";
      close += "}";
      start = dot + 1;
    }
    // A choice takes its last name (never the default); a value is the JSON it is written as.
    std::string value = k.kind == ScenarioKey::Kind::kBool     ? "false"
                        : k.kind == ScenarioKey::Kind::kInt    ? "7"
                        : k.kind == ScenarioKey::Kind::kChoice ? "\"" + k.choices().back() + "\""
                        : k.kind != ScenarioKey::Kind::kVector
                            ? "0.0123"
                            : (k.size == 2 ? "[0.01, 0.02]" : "[0.01, 0.02, 0.03]");
    // Other keys the chosen value needs: minimum_jerk needs waypoints, smc a schedule design.
    std::string extra;
    if (path == "trajectory.type") {
      extra = ", waypoints: [{time: 0, position: [0, 0, 0]}, {time: 1, position: [1, 0, 0]}]";
    }
    const Scenario s =
        ParseScenario(yaml + path.substr(start) + ": " + value + extra + close + "\n", "key.yaml");
    std::string pointer = "/" + path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    EXPECT_EQ(ScenarioToJson(s)[nlohmann::json::json_pointer(pointer)],
              nlohmann::json::parse(value))
        << path;
  }
}

}  // namespace
}  // namespace slung
