// Runs `slung capacity` as a user would: outputs and summary table, bad input (exit 2, nothing
// written).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using ::slung::test::CommandResult;
using ::slung::test::Shell;
using ::slung::test::Slung;
using ::slung::test::Slurp;
using ::testing::HasSubstr;

class SlungCapacityTest : public slung::test::ScratchDirectoryTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string Out() const { return (dir_ / "out").string(); }
};

TEST_F(SlungCapacityTest, ScenarioWithoutRotorsIsBadInput) {
  const std::string yaml = Write("plain.yaml", "simulation: {duration: 2}\n");
  const CommandResult run = Slung("capacity " + yaml + " --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("plain.yaml"));
  EXPECT_THAT(run.output, HasSubstr("capacity needs rotors.max_thrust"));
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(SlungCapacityTest, BadOptionsAreBadInput) {
  const std::string yaml = Write("r.yaml", "rotors: {max_thrust: 6}\nsimulation: {duration: 2}\n");
  CommandResult run = Slung("capacity " + yaml + " --controllers var_param,pid --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("unknown controller 'pid'"));
  run = Slung("capacity " + yaml + " --min 1 --max 0.5 --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--max"));
  run = Slung("capacity " + yaml + " --tolerance 0 --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  const std::string bad = Write("bad.yaml", "rotors: {max_thrust: -1}\n");
  run = Slung("capacity " + bad + " --out " + Out());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("rotors.max_thrust"));
  EXPECT_FALSE(fs::exists(Out()));
}

// A short hover-and-step task: capacity.json and capacity.md are written, the table printed,
// and the reported capacity is below the static hover bound with the bracket verified.
TEST_F(SlungCapacityTest, WritesJsonAndMarkdown) {
  const std::string yaml =
      Write("short.yaml",
            "name: short\ntrajectory: {type: set_point, position: [0.5, 0.5, 0.5]}\n"
            "rotors: {max_thrust: 6}\nsimulation: {duration: 6}\n");
  const std::string args = "capacity " + yaml +
                           " --controllers var_param --tolerance 0.05 --check-points 0 "
                           "--final-error 0.2 --out " +
                           Out();
  // An older run's set and a file of the user's: a failed write (a file-size limit, as a full
  // disk would) leaves them exactly as they were; a success replaces the set, keeps the rest.
  fs::create_directories(Out());
  std::ofstream(fs::path(Out()) / "capacity.json") << "old";
  std::ofstream(fs::path(Out()) / "notes.txt") << "mine";
  const CommandResult failed = Shell("trap '' XFSZ; ulimit -f 4; $SLUNG " + args);
  EXPECT_EQ(failed.exit_code, 2) << failed.output;
  EXPECT_THAT(failed.output, HasSubstr((fs::path(Out()) / "capacity.json").string()));
  std::set<std::string> left;
  for (const auto& e : fs::directory_iterator(Out())) left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"capacity.json", "notes.txt"}));
  EXPECT_EQ(Slurp(fs::path(Out()) / "capacity.json"), "old");

  const CommandResult run = Slung(args);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  left.clear();
  for (const auto& e : fs::directory_iterator(Out())) left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"capacity.json", "capacity.md", "notes.txt"}));
  EXPECT_EQ(Slurp(fs::path(Out()) / "notes.txt"), "mine");
  EXPECT_THAT(run.output, HasSubstr("static hover bound"));
  EXPECT_THAT(run.output, HasSubstr("var_param m_p = 0.0500 kg: completes"));
  const auto json = nlohmann::json::parse(Slurp(fs::path(Out()) / "capacity.json"));
  EXPECT_EQ(json["scenario"], "short");
  const double bound = json["static_hover_bound"].get<double>();
  EXPECT_NEAR(bound, 24.0 / 9.81 - json["quadrotor_mass"].get<double>(), 1e-9);
  const auto& c = json["controllers"][0];
  EXPECT_EQ(c["controller"], "var_param");
  EXPECT_TRUE(c["bracket_ok"].get<bool>()) << c.dump(1);
  EXPECT_LE(c["capacity"].get<double>(), bound);
  EXPECT_FALSE(c["above"]["completes"].get<bool>());
  EXPECT_THAT(Slurp(fs::path(Out()) / "capacity.md"), HasSubstr("# Payload capacity: `short`"));
}

}  // namespace
