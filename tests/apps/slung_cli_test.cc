// The command line as a newcomer meets it: --version, a mistyped command, the example at the
// end of each --help, `--set KEY=VALUE`, the version in the outputs and the flight warnings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "slung_source_paths.h"
#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using ::slung::test::CommandResult;
using ::slung::test::Slung;
using ::slung::test::Slurp;
using ::testing::HasSubstr;
using ::testing::Not;

const char* kCommands[] = {"simulate", "reproduce", "verify", "design", "sweep", "capacity"};

// The project version as the top-level CMakeLists.txt declares it.
std::string ProjectVersion() {
  const std::string cmake = Slurp(fs::path(SLUNG_SOURCE_DIR) / "CMakeLists.txt");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(slung VERSION ([0-9.]+))")));
  return m.size() > 1 ? m[1].str() : "";
}

// The command line after "Example...:" at the end of `help`, with "slung" as its first word.
std::string ExampleOf(const std::string& help) {
  const size_t at = help.rfind("Example");
  if (at == std::string::npos) return "";
  const size_t line = help.find('\n', at);
  std::string example = help.substr(line + 1);
  example.erase(0, example.find_first_not_of(' '));
  while (!example.empty() && (example.back() == '\n' || example.back() == ' ')) example.pop_back();
  return example;
}

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The backticked names in the first column of the table under `header` in docs/outputs.md.
std::set<std::string> DocumentedNames(const std::string& header) {
  const std::string doc = Slurp(fs::path(SLUNG_SOURCE_DIR) / "docs" / "outputs.md");
  std::set<std::string> names;
  std::istringstream in(doc.substr(doc.find(header)));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line) && line.starts_with("|")) {
    const size_t open = line.find('`');
    if (open != 2) continue;
    names.insert(line.substr(open + 1, line.find('`', open + 1) - open - 1));
  }
  return names;
}

// The dotted keys of `j` down to its leaves (the resolved scenario as one key), with the
// channel names written <c> and the axes <axis> as docs/outputs.md lists them.
void CollectKeys(const nlohmann::json& j, const std::string& prefix, std::set<std::string>* keys) {
  for (const auto& [name, value] : j.items()) {
    std::string part = name;
    if (prefix == "iae." || prefix == "metrics.channels.") part = "<c>";
    if (prefix == "final_position_error." && name != "norm") part = "<axis>";
    const std::string key = prefix + part;
    if (value.is_object() && key != "scenario") {
      CollectKeys(value, key + ".", keys);
    } else {
      keys->insert(key);
    }
  }
}

class SlungCliTest : public slung::test::ScratchDirectoryTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  nlohmann::json Json(const fs::path& path) { return nlohmann::json::parse(Slurp(path)); }
};

TEST_F(SlungCliTest, VersionPrintsTheProjectVersionAndTheSource) {
  const CommandResult run = Slung("--version");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.output, HasSubstr("slung " + ProjectVersion() + " (source "));
}

TEST_F(SlungCliTest, UnknownCommandSuggestsTheNearest) {
  const CommandResult typo = Slung("simulat examples/scenarios/paper-p2p-1kg.yaml");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_THAT(typo.output, HasSubstr("unknown command 'simulat'; did you mean 'simulate'?"));
  const CommandResult far = Slung("frobnicate");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_THAT(far.output, HasSubstr("unknown command 'frobnicate' (commands: simulate,"));
  EXPECT_THAT(far.output, Not(HasSubstr("did you mean")));
}

TEST_F(SlungCliTest, EveryHelpEndsWithAnExampleOnShippedFiles) {
  for (const char* command : kCommands) {
    SCOPED_TRACE(command);
    const CommandResult help = Slung(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0);
    const std::vector<std::string> words = Words(ExampleOf(help.output));
    ASSERT_GE(words.size(), 2u) << help.output;
    EXPECT_EQ(words[0], "slung");
    EXPECT_EQ(words[1], command);
    for (const std::string& w : words) {
      if (w.ends_with(".yaml") && w.find("out/") != 0) {
        EXPECT_TRUE(fs::exists(fs::path(SLUNG_SOURCE_DIR) / w)) << w;
      }
    }
  }
}

TEST_F(SlungCliTest, TheSimulateAndVerifyExamplesRun) {
  for (const char* command : {"simulate", "verify"}) {
    std::string example = ExampleOf(Slung(std::string(command) + " --help").output);
    example.erase(0, example.find(' ') + 1);  // without "slung"
    const size_t out = example.find("--out ");
    if (out != std::string::npos) example = example.substr(0, out);
    const CommandResult run = Slung(example + " --out " + (dir_ / command).string());
    EXPECT_EQ(run.exit_code, 0) << example << "\n" << run.output;
  }
}

TEST_F(SlungCliTest, ExitCode4IsExplainedForVerifyAndDesign) {
  EXPECT_THAT(Slung("verify --help").output, HasSubstr("4 some mass is not certified"));
  EXPECT_THAT(Slung("design --help").output, HasSubstr("4 no feasible schedule was found"));
  EXPECT_THAT(Slung("--help").output, HasSubstr("4 `verify`: some payload mass"));
}

TEST_F(SlungCliTest, OutputsRecordTheVersion) {
  const std::string scenario = Write("s.yaml", "name: s\nsimulation: {duration: 1}\n");
  ASSERT_EQ(Slung("simulate " + scenario + " -q --out " + (dir_ / "sim").string()).exit_code, 0);
  const nlohmann::json summary = Json(dir_ / "sim" / "summary.json");
  EXPECT_EQ(summary["slung"]["version"], ProjectVersion());
  EXPECT_TRUE(summary["slung"]["commit"].is_string());
  const fs::path certificate = dir_ / "certificate.json";
  ASSERT_EQ(
      Slung("verify examples/schedules/designed.yaml -q --masses 0.5 --out " + certificate.string())
          .exit_code,
      0);
  EXPECT_EQ(Json(certificate)["slung"]["version"], ProjectVersion());
}

// The columns of every controller's flights together are the documented ones (the
// disturbance-adaptive controller adds its estimate's).
TEST_F(SlungCliTest, OutputsMdDocumentsEveryColumnAndKey) {
  const fs::path out = dir_ / "out";
  std::set<std::string> columns;
  for (const char* controller : {"var_param", "disturbance_adaptive"}) {
    const fs::path dir = dir_ / controller;
    const CommandResult run =
        Slung("simulate examples/scenarios/noisy-sensors.yaml -q --out " + dir.string() +
              " --set simulation.duration=1 --set " + "controller.type=" + controller);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const std::string csv = Slurp(dir / "trajectory.csv");
    std::istringstream header(csv.substr(0, csv.find('\n')));
    for (std::string c; std::getline(header, c, ',');) columns.insert(c);
  }
  EXPECT_EQ(columns, DocumentedNames("| column | unit | frame | meaning |"));
  ASSERT_EQ(Slung("simulate examples/scenarios/noisy-sensors.yaml -q --out " + out.string() +
                  " --set simulation.duration=1")
                .exit_code,
            0);
  std::set<std::string> keys;
  CollectKeys(Json(out / "summary.json"), "", &keys);
  EXPECT_EQ(keys, DocumentedNames("| key | unit | meaning |"));
}

// --set gives exactly the flight of a file that holds the value.
TEST_F(SlungCliTest, SetIsTheSameAsWritingTheKeyInTheFile) {
  const std::string base = "name: s\nsimulation: {duration: 2}\n";
  const std::string light = Write("light.yaml", base + "payload: {mass: 0.5}\n");
  const std::string heavy = Write("heavy.yaml", base + "payload: {mass: 1.25}\n");
  const std::string out_set = (dir_ / "set").string(), out_file = (dir_ / "file").string();
  const CommandResult set = Slung("simulate --set payload.mass=0.8 " + light +
                                  " --set payload.mass=1.25 --no-timing -q --out " + out_set);
  ASSERT_EQ(set.exit_code, 0) << set.output;
  ASSERT_EQ(Slung("simulate " + heavy + " --no-timing -q --out " + out_file).exit_code, 0);
  EXPECT_EQ(Slurp(fs::path(out_set) / "trajectory.csv"),
            Slurp(fs::path(out_file) / "trajectory.csv"));
  const nlohmann::json summary = Json(fs::path(out_set) / "summary.json");
  EXPECT_EQ(summary["scenario"]["payload"]["mass"], 1.25);  // the last --set wins
  EXPECT_EQ(summary, Json(fs::path(out_file) / "summary.json"));
}

TEST_F(SlungCliTest, SetIsCheckedLikeTheFile) {
  const std::string scenario = Write("s.yaml", "name: s\nsimulation: {duration: 1}\n");
  const std::string out = (dir_ / "out").string();
  const auto bad = [&](const std::string& set) {
    const CommandResult run = Slung("simulate " + scenario + " --set " + set + " --out " + out);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_FALSE(fs::exists(out));
    return run.output;
  };
  EXPECT_THAT(bad("payload.mass=-1"),
              HasSubstr("s.yaml with --set payload.mass=-1: key 'payload.mass': expected a "
                        "positive finite number (kg), got '-1'"));
  EXPECT_THAT(bad("payload.mas=1"), HasSubstr("did you mean 'payload.mass'?"));
  EXPECT_THAT(bad("payload.mass"), HasSubstr("--set 'payload.mass': expected KEY=VALUE"));
  EXPECT_THAT(bad("'wind.turbulence.sigma=[1, 2'"), HasSubstr("the value is not valid YAML"));
  EXPECT_THAT(bad("simulation=1"), HasSubstr("key 'simulation': is a section of the scenario"));
  const CommandResult capacity = Slung(
      "capacity examples/capacity/paper-p2p-rotors.yaml --set rotors.max_thrust=-2 --out " + out);
  EXPECT_EQ(capacity.exit_code, 2);
  EXPECT_THAT(capacity.output, HasSubstr("rotors.max_thrust"));
  EXPECT_FALSE(fs::exists(out));
  const std::string design = "design examples/designs/default.yaml --out " + out + "/s.yaml ";
  const CommandResult mass = Slung(design + "--set payload.mass=-1");
  EXPECT_EQ(mass.exit_code, 2);
  EXPECT_THAT(mass.output, HasSubstr("with --set payload.mass=-1: key 'payload.mass'"));
  const CommandResult smc = Slung(design + "--set controller.type=smc");
  EXPECT_EQ(smc.exit_code, 2);
  EXPECT_THAT(smc.output, HasSubstr("a design flies controller.type: var_param"));
  EXPECT_FALSE(fs::exists(out + "/s.yaml"));
}

TEST_F(SlungCliTest, SweepSetIsCheckedBeforeAnyFlight) {
  const std::string sweep = "examples/sweeps/p2p-mass-grid.yaml";
  const std::string out = (dir_ / "sweep").string();
  const CommandResult seed = Slung("sweep " + sweep + " --set seed=3 --out " + out);
  EXPECT_EQ(seed.exit_code, 2);
  EXPECT_THAT(seed.output, HasSubstr("--set seed"));
  const CommandResult swept = Slung("sweep " + sweep + " --set payload.mass=1 --out " + out);
  EXPECT_EQ(swept.exit_code, 2);
  EXPECT_THAT(swept.output, HasSubstr("is a swept parameter"));
  const CommandResult range =
      Slung("sweep " + sweep + " --set vehicle.cable_length=0 --out " + out);
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_THAT(range.output, HasSubstr("vehicle.cable_length"));
  EXPECT_FALSE(fs::exists(out));
}

// --quiet: no progress and no file list, only the flights flown and their outcome.
TEST_F(SlungCliTest, SweepQuietPrintsTwoLines) {
  const CommandResult run = Slung("sweep examples/sweeps/p2p-mass-grid.yaml --no-plots -q --out " +
                                  (dir_ / "sweep").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, testing::MatchesRegex("flew 30 flights [^\n]*\n30 ok, [^\n]*\n"));
  const CommandResult loud = Slung("sweep examples/sweeps/p2p-mass-grid.yaml --no-plots --out " +
                                   (dir_ / "loud").string());
  EXPECT_THAT(loud.output, HasSubstr("flights.csv"));
  EXPECT_THAT(loud.output, HasSubstr("30/30 flights"));
}

TEST_F(SlungCliTest, SimulatePlotsWritesTheFiguresAndTheAnimation) {
  const fs::path out = dir_ / "plots";
  const CommandResult run = Slung(
      "simulate examples/scenarios/payload-pickup-release.yaml --plots --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  if (run.output.find("gnuplot not found") != std::string::npos) GTEST_SKIP() << run.output;
  for (const char* f : {"position.png", "swing.png", "forces.png", "mass.png", "path.png"}) {
    EXPECT_EQ(Slurp(out / "plots" / f).substr(1, 3), "PNG") << f;
  }
  EXPECT_EQ(Slurp(out / "plots" / "animation.gif").substr(0, 6), "GIF89a");
  EXPECT_THAT(run.output, HasSubstr("wrote 6 figures in"));
}

// The schedule of examples/schedules/unstable-example.yaml is not certified above 1.25 kg
// (`slung verify`): at 1.5 kg the flight runs away, yet completes.
TEST_F(SlungCliTest, SimulateWarnsWhenTheFlightDiverges) {
  const std::string out = (dir_ / "unstable").string();
  const CommandResult run = Slung(
      "simulate examples/scenarios/paper-p2p-1kg.yaml -q --no-timing --set payload.mass=1.5 "
      "--set controller.gain_schedule=../schedules/unstable-example.yaml --out " +
      out);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("slung: warning: paper-p2p-1kg: diverging"));
  EXPECT_THAT(run.output, HasSubstr("far from the reference at the end"));
  const nlohmann::json summary = Json(fs::path(out) / "summary.json");
  EXPECT_EQ(summary["warnings"].size(), 2u);
  EXPECT_GT(summary["final_position_error"]["norm"].get<double>(), 1.0);

  const std::string tracked = (dir_ / "tracked").string();
  const CommandResult good =
      Slung("simulate examples/scenarios/paper-p2p-1kg.yaml -q --out " + tracked);
  EXPECT_EQ(good.exit_code, 0);
  EXPECT_THAT(good.output, Not(HasSubstr("warning")));
  EXPECT_TRUE(Json(fs::path(tracked) / "summary.json")["warnings"].empty());
}

}  // namespace
