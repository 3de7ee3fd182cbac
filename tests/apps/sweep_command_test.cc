// `slung sweep` as a user runs it: examples, thread independence, resume, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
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

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// "flew F flights (R resumed from the journal)" of a run's output.
std::pair<int, int> Flew(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex("flew (\\d+) flights \\((\\d+) resumed"))) {
    ADD_FAILURE() << "no 'flew' line in:\n" << output;
    return {-1, -1};
  }
  return {std::stoi(m[1]), std::stoi(m[2])};
}

const char* const kOutputs[] = {"flights.csv", "summary.json", "summary.md"};

class SweepCommandTest : public slung::test::ScratchDirectoryTest {
 protected:
  void SetUp() override {
    ScratchDirectoryTest::SetUp();
    // Short flights in turbulence: each flight's seed changes its result.
    std::ofstream(dir_ / "scenario.yaml")
        << "payload: {mass: 0.5}\nwind: {mean: [1, 0, 0], turbulence: {sigma: [0.6, 0.6, "
           "0.3]}}\nsimulation: {duration: 2}\n";
    Sweep(24);
  }

  void Sweep(int flights) {
    std::ofstream(dir_ / "sweep.yaml") << "scenario: scenario.yaml\nseed: 9\nflights: " << flights
                                       << "\nparameters:\n  - key: payload.mass\n    uniform: "
                                          "{min: 0.3, max: 1.2}\n  - key: "
                                          "controller.initial_mass_estimate\n    choice: [0, "
                                          "0.5]\nfailure: {peak_swing: 0.2}\n";
  }
  std::string SweepPath() const { return (dir_ / "sweep.yaml").string(); }
  std::string Out(const std::string& name) const { return (dir_ / name).string(); }
  void ExpectSameOutputs(const std::string& a, const std::string& b) {
    for (const char* f : kOutputs) {
      const std::string x = Slurp(fs::path(a) / f), y = Slurp(fs::path(b) / f);
      EXPECT_FALSE(x.empty()) << f;
      EXPECT_EQ(x, y) << f << " differs between " << a << " and " << b;
    }
  }
};

TEST_F(SweepCommandTest, ShippedExamplesRunAsIs) {
  const std::string source = SLUNG_SOURCE_DIR;
  const CommandResult run = Slung("sweep " + source + "/examples/sweeps/p2p-mass-grid.yaml --out " +
                                  Out("grid") + " --jobs 2 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<std::string> rows = Lines(Slurp(Out("grid") + "/flights.csv"));
  ASSERT_EQ(rows.size(), 31u);  // header + 6 x 5 grid points
  EXPECT_THAT(rows[0],
              HasSubstr("index,seed,status,payload.mass,controller.initial_mass_estimate"));
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_TRUE(rows[i].rfind(std::to_string(i - 1) + ",", 0) == 0) << rows[i];
  }
  if (run.output.find("gnuplot not found") == std::string::npos) {
    EXPECT_TRUE(fs::exists(Out("grid") + "/plots/histograms.png"));
    EXPECT_TRUE(fs::exists(Out("grid") + "/plots/vs_payload_mass.png"));
  }
  // The larger examples: valid as shipped and flying (a few flights each, to stay fast).
  for (const char* example :
       {"p2p-monte-carlo.yaml", "gusty-wind-intensity.yaml", "wind-direction-speed.yaml"}) {
    const CommandResult part = Slung("sweep " + source + "/examples/sweeps/" + example + " --out " +
                                     Out(example) + " --limit 2 --quiet");
    ASSERT_EQ(part.exit_code, 0) << example << "\n" << part.output;
    EXPECT_EQ(Flew(part.output), std::make_pair(2, 0)) << example;
    EXPECT_EQ(Lines(Slurp(Out(example) + "/journal/rank-0.jsonl")).size(), 2u);
  }
}

TEST_F(SweepCommandTest, OutputsAreIdenticalForAnyThreadCount) {
  const CommandResult one = Slung("sweep " + SweepPath() + " --out " + Out("j1") + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const CommandResult two = Slung("sweep " + SweepPath() + " --out " + Out("j2") + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(Flew(one.output), std::make_pair(24, 0));
  ExpectSameOutputs(Out("j1"), Out("j2"));
  // The seeds matter: flights differ, so identity is not trivial.
  const std::vector<std::string> rows = Lines(Slurp(Out("j1") + "/flights.csv"));
  ASSERT_EQ(rows.size(), 25u);
  EXPECT_NE(rows[1].substr(rows[1].find(',')), rows[2].substr(rows[2].find(',')));
}

TEST_F(SweepCommandTest, AnInterruptedCampaignResumesWithoutRedoingFinishedFlights) {
  ASSERT_EQ(Slung("sweep " + SweepPath() + " --out " + Out("fresh") + " --no-plots").exit_code, 0);
  // Stop after 7 flights: no final outputs yet, 7 journal lines.
  const CommandResult part =
      Slung("sweep " + SweepPath() + " --out " + Out("resumed") + " --limit 7 --jobs 2");
  ASSERT_EQ(part.exit_code, 0) << part.output;
  EXPECT_EQ(Flew(part.output), std::make_pair(7, 0));
  EXPECT_THAT(part.output, HasSubstr("7 of 24 flights finished"));
  EXPECT_FALSE(fs::exists(Out("resumed") + "/flights.csv"));
  const fs::path journal = Out("resumed") + "/journal/rank-0.jsonl";
  std::vector<std::string> lines = Lines(Slurp(journal));
  ASSERT_EQ(lines.size(), 7u);
  // Lose two records and tear the last one, as a crash in the middle of a write would.
  {
    std::ofstream out(journal, std::ios::trunc | std::ios::binary);
    for (int k = 0; k < 4; ++k) out << lines[k] << "\n";
    out << lines[4].substr(0, lines[4].size() / 3);
  }
  const CommandResult rest =
      Slung("sweep " + SweepPath() + " --out " + Out("resumed") + " --no-plots --jobs 2");
  ASSERT_EQ(rest.exit_code, 0) << rest.output;
  EXPECT_EQ(Flew(rest.output), std::make_pair(20, 4));  // 24 - 4 whole records
  ExpectSameOutputs(Out("fresh"), Out("resumed"));
  // A finished campaign flies nothing and rewrites the same files.
  const CommandResult again =
      Slung("sweep " + SweepPath() + " --out " + Out("resumed") + " --no-plots");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(Flew(again.output), std::make_pair(0, 24));
  ExpectSameOutputs(Out("fresh"), Out("resumed"));
}

TEST_F(SweepCommandTest, ResumingWithAChangedSweepIsRefused) {
  ASSERT_EQ(Slung("sweep " + SweepPath() + " --out " + Out("o") + " --limit 3").exit_code, 0);
  Sweep(30);
  const CommandResult changed = Slung("sweep " + SweepPath() + " --out " + Out("o"));
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_THAT(changed.output, HasSubstr("campaign.json: this directory holds a campaign started "
                                        "from a different sweep or scenario file"));
  EXPECT_THAT(changed.output, HasSubstr("--restart"));
  const CommandResult restarted =
      Slung("sweep " + SweepPath() + " --out " + Out("o") + " --restart --no-plots");
  ASSERT_EQ(restarted.exit_code, 0) << restarted.output;
  EXPECT_EQ(Flew(restarted.output), std::make_pair(30, 0));
}

TEST_F(SweepCommandTest, BadInputExitsWithCode2BeforeWritingAnything) {
  std::ofstream(dir_ / "bad.yaml") << "scenario: scenario.yaml\nflights: 10\nsed: 3\n";
  CommandResult run = Slung("sweep " + Out("bad.yaml") + " --out " + Out("o1"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("bad.yaml: key 'sed': unknown key; did you mean 'seed'?"));
  EXPECT_FALSE(fs::exists(Out("o1")));
  // A scenario key that does not exist: refused at start, not as 10 failed flights.
  std::ofstream(dir_ / "typo.yaml")
      << "scenario: scenario.yaml\nflights: 10\nparameters:\n  - key: payload.mas\n    "
         "uniform: {min: 0.2, max: 1}\n";
  run = Slung("sweep " + Out("typo.yaml") + " --out " + Out("o2"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("typo.yaml: key 'parameters[0].key'"));
  EXPECT_THAT(run.output, HasSubstr("did you mean 'payload.mass'?"));
  EXPECT_FALSE(fs::exists(Out("o2")));
  run = Slung("sweep " + Out("missing.yaml") + " --out " + Out("o3"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.output, HasSubstr("missing.yaml: cannot open"));
  run = Slung("sweep " + SweepPath() + " --out " + Out("o4") + " --jobs -1");
  EXPECT_EQ(run.exit_code, 2);
  run = Slung("sweep " + SweepPath() + " --out ''");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("the output path is empty"));
}

// The size budget: above --max-flights a campaign is refused before anything is flown or
// written; an explicit --max-flights lets it through.
TEST_F(SweepCommandTest, CampaignSizeBudgetIsEnforcedUnlessRaised) {
  Sweep(200001);
  CommandResult run = Slung("sweep " + SweepPath() + " --out " + Out("big"));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("200001 flights, more than --max-flights 100000"));
  EXPECT_FALSE(fs::exists(Out("big")));
  Sweep(3);
  run = Slung("sweep " + SweepPath() + " --out " + Out("small") + " --max-flights 2");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_FALSE(fs::exists(Out("small")));
  run = Slung("sweep " + SweepPath() + " --out " + Out("small") + " --max-flights 3 -q --no-plots");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  for (const char* f : kOutputs) EXPECT_TRUE(fs::exists(fs::path(Out("small")) / f)) << f;
  for (const auto& e : fs::directory_iterator(Out("small"))) {
    EXPECT_EQ(e.path().filename().string().rfind(".slung-stage-", 0), std::string::npos);
  }
}

}  // namespace
