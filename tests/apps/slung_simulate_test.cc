// Runs the slung executable as a user would and checks exit codes, messages and outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "slung_source_paths.h"
#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using ::slung::test::CommandResult;
using ::slung::test::Shell;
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
  EXPECT_FALSE(fs::exists(Out())) << "an exit-3 run leaves no empty --out directory";
  EXPECT_EQ(Listing(), std::set<std::string>{"scenario.yaml"});
}

// trajectory.csv is written while the flight runs: a failure after several pieces of it have
// gone to the file still leaves nothing (no --out, no temporary file).
TEST_F(SlungSimulateTest, AFailureLateInTheFlightLeavesNoPartialTrajectory) {
  const CommandResult run =
      Slung("simulate " +
            Scenario("payload: {mass: 0.5, changes: [{time: 8, mass: 1.0e40}]}\n"
                     "simulation: {duration: 20}\n") +
            " --out " + Out());
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_THAT(run.output, HasSubstr("simulation failed at t = 8 s"));
  EXPECT_FALSE(fs::exists(Out()));
  EXPECT_EQ(Listing(), std::set<std::string>{"scenario.yaml"});
}

TEST_F(SlungSimulateTest, ChatteringEventsExitWith3NamingTheEvent) {
  // A snatch with restitution 0.5 rebounds, and the cable tightens again ever sooner until a
  // rebound is captured: with a minimum event interval of 1 s that is chattering.
  const CommandResult run =
      Slung("simulate " +
            Scenario("payload: {mass: 0.5}\ninitial_state: {position: [0, 0, 10]}\n"
                     "trajectory: {type: set_point, position: [0, 0, 2]}\n"
                     "vehicle: {cable: {restitution: 0.5}}\n"
                     "simulation: {duration: 3, min_event_interval: 1}\n") +
            " --out " + Out());
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_THAT(run.output, HasSubstr("simulation failed at t = "));
  EXPECT_THAT(run.output, HasSubstr("plant: cable"));
  EXPECT_THAT(run.output, HasSubstr("chattering (Zeno) events"));
  EXPECT_FALSE(fs::exists(Out()));
}

// A write that fails half-way through the set (here the file-size limit, as a full disk would)
// leaves the previous run's files as they were and no new file beside them.
TEST_F(SlungSimulateTest, AFailedWriteLeavesThePreviousOutputUntouched) {
  fs::create_directories(Out());
  std::ofstream(fs::path(Out()) / "summary.json") << "previous run";
  // trajectory.csv (~1.6 kB) fits in 4 kB, summary.json (~5 kB) does not.
  const std::string scenario = Scenario("simulation: {duration: 0.1, log_period: 0.05}\n");
  const CommandResult run =
      Shell("trap '' XFSZ; ulimit -f 4; $SLUNG simulate " + scenario + " --out " + Out());
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("File too large"));
  // The message names the file the user asked for, not its staged name.
  EXPECT_THAT(run.output, HasSubstr((fs::path(Out()) / "summary.json").string()));
  EXPECT_THAT(run.output, Not(HasSubstr(".slung-stage")));
  EXPECT_EQ(Slurp(fs::path(Out()) / "summary.json"), "previous run");
  std::set<std::string> left;
  for (const auto& e : fs::directory_iterator(Out())) left.insert(e.path().filename().string());
  EXPECT_EQ(left, std::set<std::string>{"summary.json"});
}

TEST_F(SlungSimulateTest, OutputPathIsCheckedBeforeFlying) {
  const std::string scenario = Scenario("simulation: {duration: 3600}\n");  // never flown
  const CommandResult empty = Slung("simulate " + scenario + " --out ''");
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_THAT(empty.output, HasSubstr("the output path is empty"));
  std::string long_name(4060, 'o');
  long_name[100] = '/';
  const std::string long_out = (dir_ / long_name).string();
  const CommandResult too_long = Slung("simulate " + scenario + " --out " + long_out);
  EXPECT_EQ(too_long.exit_code, 2) << too_long.output;
  EXPECT_THAT(too_long.output, HasSubstr("characters long"));
  EXPECT_EQ(Listing(), std::set<std::string>{"scenario.yaml"});
}

// SIGTERM or SIGINT mid-run removes the staged files; a staging directory left by a killed
// (SIGKILL) process is removed by the next run.
TEST_F(SlungSimulateTest, SignalsLeaveNoTemporariesAndStaleOnesAreRemoved) {
  const std::string scenario = Scenario("simulation: {duration: 3600}\n");
  for (const char* sig : {"TERM", "INT", "KILL"}) {
    // Wait for the staging directory (created before the flight), then signal the run.
    const CommandResult run = Shell("set -m; $SLUNG simulate " + scenario + " --out " + Out() +
                                    " & pid=$!; until ls -d " + dir_.string() +
                                    "/.slung-stage-* >/dev/null 2>&1; do sleep 0.02; done; "
                                    "kill -" +
                                    sig + " $pid; wait $pid; echo status=$?");
    EXPECT_THAT(run.output, HasSubstr("status=")) << run.output;
    EXPECT_FALSE(fs::exists(Out()));
    if (std::string(sig) != "KILL") {
      EXPECT_EQ(Listing(), std::set<std::string>{"scenario.yaml"}) << sig;
    } else {
      EXPECT_EQ(Listing().size(), 2u) << "SIGKILL cannot be caught: the staging stays";
    }
  }
  const std::string quick = Scenario("simulation: {duration: 0.1, log_period: 0.05}\n");
  ASSERT_EQ(Slung("simulate " + quick + " --out " + Out() + " -q").exit_code, 0);
  EXPECT_EQ(Listing(), (std::set<std::string>{"scenario.yaml", "out"}));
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

// summary.json against metrics recomputed here from trajectory.csv alone: the trapezoidal
// integral of |error| (the exact integral of the piecewise-linear |e| differs only at sign
// changes), the last row, the largest swing gamma = acos(cos(alpha) cos(beta)).
TEST_F(SlungSimulateTest, SummaryAgreesWithMetricsRecomputedFromTheCsv) {
  const std::string scenario =
      std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-helix-0.5kg.yaml";
  ASSERT_EQ(
      Slung("simulate " + scenario + " -q --no-timing --set simulation.duration=8 --out " + Out())
          .exit_code,
      0);
  std::istringstream csv(Slurp(fs::path(Out()) / "trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  std::map<std::string, size_t> column;
  {
    std::istringstream header(line);
    std::string name;
    while (std::getline(header, name, ',')) column[name] = column.size();
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  ASSERT_GT(rows.size(), 100u);
  const auto at = [&](size_t k, const std::string& name) { return rows[k][column.at(name)]; };
  const auto error = [&](size_t k, const std::string& channel) {
    if (channel == "alpha" || channel == "beta") return at(k, channel);
    return at(k, channel) - at(k, channel + "_d");
  };
  const auto summary = nlohmann::json::parse(Slurp(fs::path(Out()) / "summary.json"));
  for (const std::string channel : {"x", "y", "z", "alpha", "beta"}) {
    double iae = 0.0;
    for (size_t k = 1; k < rows.size(); ++k) {
      iae += 0.5 * (at(k, "t") - at(k - 1, "t")) *
             (std::abs(error(k, channel)) + std::abs(error(k - 1, channel)));
    }
    EXPECT_NEAR(summary["iae"][channel].get<double>(), iae, 1e-3 * iae + 1e-6) << channel;
    if (channel.size() == 1) {
      EXPECT_NEAR(summary["final_position_error"][channel].get<double>(),
                  error(rows.size() - 1, channel), 1e-6)
          << channel;
    }
  }
  double peak_swing = 0.0;
  for (size_t k = 0; k < rows.size(); ++k) {
    peak_swing =
        std::max(peak_swing, std::acos(std::cos(at(k, "alpha")) * std::cos(at(k, "beta"))));
  }
  EXPECT_NEAR(summary["peak_swing"].get<double>(), peak_swing, 1e-6);
  EXPECT_NEAR(summary["final_mass_estimate"].get<double>(), at(rows.size() - 1, "m_hat"), 1e-6);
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
