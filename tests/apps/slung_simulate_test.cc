// Runs the slung executable as a user would and checks exit codes, messages and outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using ::slung::test::CommandResult;
using ::slung::test::Slung;
using ::slung::test::Slurp;

class SlungSimulateTest : public slung::test::ScratchDirectoryTest {
 protected:
  // Writes a scenario file and returns its path.
  std::string Scenario(const std::string& yaml) {
    const fs::path path = dir_ / "scenario.yaml";
    std::ofstream(path) << yaml;
    return path.string();
  }
  std::string Out() const { return (dir_ / "out").string(); }

  // Runs `simulate` on `yaml` and checks that it failed with exit 2 and wrote nothing.
  std::string ExpectBadInput(const std::string& yaml) {
    const CommandResult run = Slung("simulate " + Scenario(yaml) + " --out " + Out());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_FALSE(fs::exists(Out())) << "output written despite bad input";
    EXPECT_THAT(run.output, HasSubstr("scenario.yaml"));
    return run.output;
  }
};

TEST_F(SlungSimulateTest, HelpDescribesTheCommand) {
  const CommandResult top = Slung("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.output, HasSubstr("simulate"));
  EXPECT_THAT(top.output, HasSubstr("Exit codes"));
  const CommandResult sim = Slung("simulate --help");
  EXPECT_EQ(sim.exit_code, 0);
  EXPECT_THAT(sim.output, HasSubstr("trajectory.csv"));
  EXPECT_THAT(sim.output, HasSubstr("--out"));
}

TEST_F(SlungSimulateTest, MissingFile) {
  const CommandResult run = Slung("simulate " + (dir_ / "nope.yaml").string() + " --out " + Out());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("nope.yaml: cannot open the file"));
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(SlungSimulateTest, MalformedYaml) {
  EXPECT_THAT(ExpectBadInput("payload: {mass: [1, 2\n"), HasSubstr("malformed YAML at line"));
}

TEST_F(SlungSimulateTest, UnknownKeySuggestsTheNearest) {
  EXPECT_THAT(ExpectBadInput("payload:\n  mas: 1.0\n"),
              HasSubstr("key 'payload.mas': unknown key; did you mean 'payload.mass'?"));
  EXPECT_THAT(ExpectBadInput("controler: {}\n"), HasSubstr("did you mean 'controller'?"));
}

TEST_F(SlungSimulateTest, WrongTypeAndOutOfRange) {
  EXPECT_THAT(ExpectBadInput("payload: {mass: heavy}\n"),
              HasSubstr("key 'payload.mass': expected a positive finite number (kg)"));
  EXPECT_THAT(ExpectBadInput("payload: {mass: -0.5}\n"),
              HasSubstr("key 'payload.mass': expected a positive finite number (kg), got '-0.5'"));
  EXPECT_THAT(ExpectBadInput("vehicle: {cable_length: 0}\n"), HasSubstr("vehicle.cable_length"));
  EXPECT_THAT(ExpectBadInput("payload: {mass: .nan}\n"), HasSubstr("payload.mass"));
  EXPECT_THAT(ExpectBadInput("simulation: {relative_tolerance: -1e-6}\n"),
              HasSubstr("key 'simulation.relative_tolerance': expected a number in"));
  EXPECT_THAT(ExpectBadInput("trajectory: {type: circle}\n"),
              HasSubstr("expected one of set_point, helix, minimum_jerk"));
  EXPECT_THAT(ExpectBadInput("initial_state: {position: [0, 0]}\n"),
              HasSubstr("expected a list of 3 finite numbers"));
}

TEST_F(SlungSimulateTest, NumericalFailureExitsWith3AndTheTime) {
  const CommandResult run = Slung(
      "simulate " + Scenario("simulation: {max_steps: 3, log_period: 5}\n") + " --out " + Out());
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_THAT(run.output, HasSubstr("simulation failed at t = "));
  EXPECT_FALSE(fs::exists(fs::path(Out()) / "trajectory.csv"));
}

TEST_F(SlungSimulateTest, PaperCaseWritesCsvAndSummaryDeterministically) {
  const std::string scenario =
      std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-p2p-1kg.yaml";
  const CommandResult first = Slung("simulate " + scenario + " --no-timing --out " + Out());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string csv = Slurp(fs::path(Out()) / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n'))
                .rfind("t,x,y,z,vx,vy,vz,alpha,beta,alpha_dot,beta_dot,qw,qx,qy,qz,wx,wy,wz,thrust,"
                       "tau_x,tau_y,tau_z,fe_x,fe_y,fe_z,xl,yl,zl,tension,m_hat,x_d,y_d,z_d",
                       0),
            0u);
  const auto summary = nlohmann::json::parse(Slurp(fs::path(Out()) / "summary.json"));
  for (const char* key : {"x", "y", "z", "alpha", "beta"})
    EXPECT_TRUE(summary["iae"].contains(key));
  EXPECT_EQ(summary["scenario"]["payload"]["mass"], 1.0);
  EXPECT_EQ(summary["scenario"]["vehicle"]["quadrotor_mass"], 1.008);
  EXPECT_GT(summary["solver"]["steps"].get<int>(), 0);
  EXPECT_FALSE(summary.contains("wall_time"));
  // Same inputs, same bytes.
  const std::string out2 = (dir_ / "out2").string();
  ASSERT_EQ(Slung("simulate " + scenario + " --no-timing --out " + out2).exit_code, 0);
  EXPECT_EQ(Slurp(fs::path(out2) / "trajectory.csv"), csv);
  EXPECT_EQ(Slurp(fs::path(out2) / "summary.json"), Slurp(fs::path(Out()) / "summary.json"));
}

TEST_F(SlungSimulateTest, UnwritableOutputDirectory) {
  const fs::path blocker = dir_ / "file";
  std::ofstream(blocker) << "x";
  const CommandResult run =
      Slung("simulate " + Scenario("") + " --out " + (blocker / "sub").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("cannot create output directory"));
}

}  // namespace
