// Runs `slung design` as a user would: exit codes, messages, outputs, determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "config/gain_schedule_yaml.h"
#include "slung_source_paths.h"
#include "stability/stability_certificate.h"
#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using ::slung::test::CommandResult;
using ::slung::test::Slung;
using ::slung::test::Slurp;

class SlungDesignTest : public slung::test::ScratchDirectoryTest {
 protected:
  // A tiny design: one scenario at two masses, a handful of COBYLA evaluations.
  std::string Config(const std::string& extra = "", int evaluations = 6) {
    const std::string scenario =
        std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-p2p-0.5kg.yaml";
    const fs::path path = dir_ / "design.yaml";
    std::ofstream(path) << "name: tiny\n"
                        << "objective: {scenarios: [" << scenario << "], masses: [0.4, 1.0]}\n"
                        << "start: initial\nsmooth_stage: {enabled: false}\n"
                        << "local_stage: {max_evaluations: " << evaluations << "}\n"
                        << "report: {scenarios: [" << scenario << "]}\n"
                        << extra;
    return path.string();
  }
};

// From a start detuned on purpose (sluggish horizontal gains), so that the design has a known
// room for improvement and the summary's objectives must show it.
TEST_F(SlungDesignTest, WritesScheduleAndSummariesAndShowsProgress) {
  const fs::path out = dir_ / "out" / "schedule.yaml";
  const std::string detuned =
      "parametrisation: {gains: {kpq_xy: {initial: 0.3}, kdq_xy: {initial: 1.0}}}\n";
  const CommandResult r =
      Slung("design " + Config(detuned, 12) + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("eval"));
  EXPECT_THAT(r.output, HasSubstr("best feasible"));
  EXPECT_THAT(r.output, HasSubstr("summed IAE"));
  const auto schedule = slung::LoadGainSchedule(out.string());
  slung::CertificateOptions cert;
  cert.margin = 0.1;  // the default margin of DESIGN.yaml
  EXPECT_TRUE(
      slung::CertifyGainSchedule(*schedule, slung::ParseMassRange("0:1.5:0.01"), cert).pass);
  const nlohmann::json summary =
      nlohmann::json::parse(Slurp(dir_ / "out" / "schedule.summary.json"));
  EXPECT_LT(summary["objective"]["designed"].get<double>(),
            0.99 * summary["objective"]["start"].get<double>());
  EXPECT_EQ(summary["designed"]["cases"].size(), 1u);
  EXPECT_EQ(summary["paper_table2"]["cases"].size(), 1u);
  EXPECT_LE(summary["designed"]["max_spectral_abscissa"].get<double>(), -0.1);
  EXPECT_THAT(Slurp(dir_ / "out" / "schedule.summary.md"), HasSubstr("| designed |"));
}

TEST_F(SlungDesignTest, ScheduleBytesDoNotDependOnTheThreadCount) {
  const std::string config = Config();
  const fs::path a = dir_ / "a.yaml", b = dir_ / "b.yaml";
  ASSERT_EQ(Slung("design " + config + " -q --out " + a.string() + " --jobs 1").exit_code, 0);
  ASSERT_EQ(Slung("design " + config + " -q --out " + b.string() + " --jobs 2").exit_code, 0);
  EXPECT_EQ(Slurp(a), Slurp(b));
  EXPECT_FALSE(Slurp(a).empty());
}

TEST_F(SlungDesignTest, BadConfigExitsTwoNamingFileAndKeyAndWritesNothing) {
  const fs::path out = dir_ / "s.yaml";
  CommandResult r =
      Slung("design " + Config("constraints: {margin: -0.5}\n") + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("design.yaml"));
  EXPECT_THAT(r.output, HasSubstr("constraints.margin"));
  EXPECT_FALSE(fs::exists(out));

  r = Slung("design " + Config("local_stag: {}\n") + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("did you mean 'local_stage'"));

  r = Slung("design " + (dir_ / "missing.yaml").string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("missing.yaml"));
  EXPECT_FALSE(fs::exists(out));
}

// Checked before the design runs (a design takes minutes): the output paths and the start
// schedule.
TEST_F(SlungDesignTest, BadOutputOrStartExitsTwoBeforeDesigning) {
  const std::string config = Config("", 1000);
  CommandResult r = Slung("design " + config + " --out " + dir_.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is a directory; expected the schedule file"));
  r = Slung("design " + config + " --out ''");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--out: the output path is empty"));
  // A name the system cannot look up (a part longer than 255 bytes) is bad input too.
  std::string overlong;
  overlong.append(300, 'n');
  r = Slung("design " + config + " --out " + (dir_ / overlong / "s.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("File name too long"));
  r = Slung("design " + config + " --out " + (dir_ / "s.yaml").string() + " --plots ''");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the output path is empty"));
  std::ofstream(dir_ / "empty.yaml") << "";
  std::ofstream(dir_ / "bad.yaml") << "type: knots\ntype: paper\n";
  const std::string original = Slurp(config);
  for (const std::string start : {".", "''", "empty.yaml", "bad.yaml", "missing.yaml"}) {
    std::string text = original;
    text.replace(text.find("start: initial"), 14, "start: " + start);
    std::ofstream(dir_ / "design.yaml") << text;
    r = Slung("design " + config + " --out " + (dir_ / "s.yaml").string());
    EXPECT_EQ(r.exit_code, 2) << start << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("key 'start'")) << start;
  }
  EXPECT_FALSE(fs::exists(dir_ / "s.yaml"));
}

TEST_F(SlungDesignTest, InfeasibleProblemExitsFourAndWritesNothing) {
  const fs::path out = dir_ / "s.yaml";
  // Below the hover thrust of the lightest case: no schedule can meet it.
  const CommandResult r =
      Slung("design " + Config("constraints: {max_thrust: 5}\n", 3) + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no feasible schedule"));
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
