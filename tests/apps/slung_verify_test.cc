// Runs `slung verify` as a user would: exit codes, the certificate text and JSON, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "config/gain_schedule_yaml.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "tests/common/cli_runner.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using ::slung::test::CommandResult;
using ::slung::test::Slung;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

const std::string kPaper = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/paper-table2.yaml";
const std::string kNarrowBand =
    std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/narrow-band-example.yaml";
const std::string kDesigned = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml";
const std::string kUnstable =
    std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/unstable-example.yaml";

// Independent of the certificate code: the spectral abscissa of A2 from its eigenvalues.
double Abscissa(const GainSchedule& schedule, double mass) {
  return ClosedLoopMatrix(schedule.Evaluate(mass), 1.0, 9.81).eigenvalues().real().maxCoeff();
}

class SlungVerifyTest : public slung::test::ScratchDirectoryTest {
 protected:
  std::string Json() const { return (dir_ / "cert.json").string(); }
  // Runs verify with `args` and checks it was rejected as bad input without writing a file.
  std::string ExpectBadInput(const std::string& args) {
    const CommandResult run = Slung("verify " + args + " --out " + Json());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_FALSE(fs::exists(Json())) << "certificate written despite bad input";
    return run.output;
  }
};

TEST_F(SlungVerifyTest, HelpDescribesTheCommand) {
  const CommandResult top = Slung("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.output, HasSubstr("verify"));
  const CommandResult help = Slung("verify --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--masses"));
  EXPECT_THAT(help.output, HasSubstr("--margin"));
  EXPECT_THAT(help.output, HasSubstr("Routh-Hurwitz"));
  EXPECT_THAT(help.output, HasSubstr("0:1.5:0.05"));  // the default range is shown
}

// Finding: Table 2 is not Hurwitz at m_p = 0. K_pL = 16m/5 and K_dL = 2m vanish there, and
// each swing block's characteristic polynomial factors as (λ² + g/L)(λ² + K_dq λ + K_pq): the
// undamped pendulum. Every m_p > 0 of the range is certified.
TEST_F(SlungVerifyTest, PaperTable2FailsOnlyAtZeroPayloadMass) {
  const PaperGainSchedule paper;
  EXPECT_NEAR(Abscissa(paper, 0.0), 0.0, 1e-9);
  const CommandResult full = Slung("verify " + kPaper + " --out " + Json());
  EXPECT_EQ(full.exit_code, 4) << full.output;
  EXPECT_THAT(full.output, HasSubstr("Overall: FAIL"));
  EXPECT_THAT(full.output, HasSubstr("1 of 31 masses not certified (first at m_p = 0 kg)"));
  const nlohmann::json cert = ReadJson(Json());
  EXPECT_FALSE(cert["pass"].get<bool>());
  ASSERT_EQ(cert["masses"].size(), 31u);  // 0:1.5:0.05 by default
  EXPECT_EQ(cert["schedule_file"], kPaper);
  for (const auto& m : cert["masses"]) {
    const double mass = m["payload_mass"].get<double>();
    EXPECT_EQ(m["pass"].get<bool>(), mass > 0.0) << mass;
  }

  const CommandResult positive = Slung("verify " + kPaper + " --masses 0.05:1.5:0.05");
  EXPECT_EQ(positive.exit_code, 0) << positive.output;
  EXPECT_THAT(positive.output, HasSubstr("Overall: PASS"));
}

TEST_F(SlungVerifyTest, CertificateAgreesWithEigenvaluesComputedHere) {
  const CommandResult run = Slung("verify " + kPaper + " --masses 0.1:1.5:0.1 --out " + Json());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json cert = ReadJson(Json());
  const PaperGainSchedule paper;
  ASSERT_EQ(cert["masses"].size(), 15u);
  for (const auto& m : cert["masses"]) {
    const double mass = m["payload_mass"].get<double>();
    EXPECT_NEAR(m["spectral_abscissa"].get<double>(), Abscissa(paper, mass), 1e-9) << mass;
    EXPECT_EQ(m["eigenvalues"].size(), 10u);
    EXPECT_EQ(m["gains"]["kpl"][0].get<double>(), 16.0 * mass / 5.0);
    EXPECT_TRUE(m["pass"].get<bool>());
    EXPECT_GT(m["lyapunov"]["min_eigenvalue"].get<double>(), 0.0);
  }
}

TEST_F(SlungVerifyTest, MarginIsEnforced) {
  // The smallest decay rate of Table 2 over 0.5–1 kg, computed here from A2's eigenvalues.
  const PaperGainSchedule paper;
  double sigma = 1e300;
  for (double m = 0.5; m <= 1.0 + 1e-9; m += 0.1) sigma = std::min(sigma, -Abscissa(paper, m));
  ASSERT_GT(sigma, 0.0);
  char below[64], above[64];
  std::snprintf(below, sizeof(below), "%.6f", 0.9 * sigma);
  std::snprintf(above, sizeof(above), "%.6f", 1.1 * sigma);
  EXPECT_EQ(Slung("verify " + kPaper + " --masses 0.5:1:0.1 --margin " + below).exit_code, 0);
  const CommandResult fail = Slung("verify " + kPaper + " --masses 0.5:1:0.1 --margin " + above);
  EXPECT_EQ(fail.exit_code, 4) << fail.output;
  EXPECT_THAT(fail.output, HasSubstr("FAIL"));
}

TEST_F(SlungVerifyTest, UnstableScheduleFailsWithExit4) {
  const CommandResult run = Slung("verify " + kUnstable + " --out " + Json());
  EXPECT_EQ(run.exit_code, 4) << run.output;
  EXPECT_THAT(run.output, HasSubstr("Overall: FAIL"));
  EXPECT_THAT(run.output, HasSubstr("Failing Routh-Hurwitz conditions"));
  const nlohmann::json cert = ReadJson(Json());
  EXPECT_FALSE(cert["pass"].get<bool>());
  // Independently: the heavy knot is unstable, the light one stable, and each mass's verdict
  // is the sign of the spectral abscissa.
  const auto schedule = LoadGainSchedule(kUnstable);
  EXPECT_GT(Abscissa(*schedule, 1.5), 0.0);
  EXPECT_LT(Abscissa(*schedule, 0.0), 0.0);
  int passed = 0, failed = 0;
  for (const auto& m : cert["masses"]) {
    const double mass = m["payload_mass"].get<double>();
    const double abscissa = Abscissa(*schedule, mass);
    if (std::abs(abscissa) < 1e-6) continue;  // too close to the boundary to call
    EXPECT_EQ(m["pass"].get<bool>(), abscissa < 0.0) << mass;
    (abscissa < 0.0 ? passed : failed)++;
  }
  EXPECT_GT(passed, 0);
  EXPECT_GT(failed, 0);
}

TEST_F(SlungVerifyTest, QuietPrintsOnlyTheVerdict) {
  const CommandResult ok = Slung("verify " + kPaper + " --masses 0.5:1:0.25 --quiet");
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.output, "verified: 3 masses in [0.5, 1] kg pass\n");
  const CommandResult bad = Slung("verify " + kUnstable + " -q");
  EXPECT_EQ(bad.exit_code, 4);
  EXPECT_THAT(bad.output, HasSubstr("verification failed"));
  EXPECT_THAT(bad.output, ::testing::Not(HasSubstr("Routh-Hurwitz")));
}

TEST_F(SlungVerifyTest, BadMassRangeExits2) {
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses 1:0:0.1"), HasSubstr("end must be >= start"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses 0:1:0"), HasSubstr("step must be > 0"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses 0:1"), HasSubstr("a:b:step"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses x:1:0.1"), HasSubstr("--masses"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses=-1"), HasSubstr("start must be >= 0"));
}

TEST_F(SlungVerifyTest, BadMarginExits2) {
  EXPECT_THAT(ExpectBadInput(kPaper + " --margin=-0.1"), HasSubstr("--margin"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --margin nan"), HasSubstr("--margin"));
  ExpectBadInput(kPaper + " --margin fast");
}

TEST_F(SlungVerifyTest, EmptyMarginAndOutputAreRefused) {
  EXPECT_THAT(ExpectBadInput(kPaper + " --margin ''"), HasSubstr("--margin"));
  const CommandResult run = Slung("verify " + kPaper + " --masses 0.5 --out ''");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--out: the output path is empty"));
  const CommandResult dir = Slung("verify " + kPaper + " --masses 0.5 --out " + dir_.string());
  EXPECT_EQ(dir.exit_code, 2) << dir.output;
  EXPECT_THAT(dir.output, HasSubstr("is a directory"));
  std::string overlong;
  overlong.append(300, 'n');
  for (const fs::path& out : {dir_ / overlong, dir_ / overlong / "v.json"}) {
    const CommandResult run_long =
        Slung("verify " + kPaper + " --masses 0.5 --out " + out.string());
    EXPECT_EQ(run_long.exit_code, 2) << run_long.output;
    EXPECT_THAT(run_long.output, HasSubstr("File name too long"));
  }
}

// 0:99999:1 once took 2 GB and wrote 397 MB; above --max-masses it is refused before any work.
TEST_F(SlungVerifyTest, MassGridBudgetIsEnforcedUnlessRaised) {
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses 0:99999:1"),
              HasSubstr("100000 masses, more than --max-masses 10000"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --masses 0:1.1:0.1 --max-masses 5"),
              HasSubstr("12 masses, more than --max-masses 5"));
  const CommandResult raised =
      Slung("verify " + kPaper + " --masses 0.1:1.1:0.1 --max-masses 11 -q --out " + Json());
  EXPECT_EQ(raised.exit_code, 0) << raised.output;
  EXPECT_TRUE(fs::exists(Json()));
}

TEST_F(SlungVerifyTest, BadScheduleFileExits2) {
  EXPECT_THAT(ExpectBadInput((dir_ / "missing.yaml").string()),
              HasSubstr("missing.yaml: cannot open gain schedule file"));
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "type: knots\nknots:\n  - {mass: 0.0, kpq: [1, 1]}\n";
  EXPECT_THAT(ExpectBadInput(bad.string()), HasSubstr("bad.yaml"));
  EXPECT_EQ(Slung("verify").exit_code, 2);  // no schedule given
}

TEST_F(SlungVerifyTest, UnwritableOutputExits2) {
  const CommandResult run =
      Slung("verify " + kPaper + " --masses 0.5 --out " + (dir_ / "no/such/dir/c.json").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_THAT(run.output, HasSubstr("no/such/dir/c.json"));
}

TEST_F(SlungVerifyTest, DisturbanceAdaptiveLoop) {
  // The default rate is certified over 0.1–2 kg; c = 3 1/s is not at 1 kg (the x–β quintic);
  // the spectral abscissa printed is that of the 14-state matrix, not of A2.
  const CommandResult ok =
      Slung("verify " + kPaper + " --controller disturbance_adaptive --masses 0.1:2:0.1");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("disturbance-adaptive"));
  const CommandResult fast =
      Slung("verify " + kPaper + " --controller disturbance_adaptive --rate 3 3 0 --masses 1");
  EXPECT_EQ(fast.exit_code, 4) << fast.output;
  EXPECT_THAT(fast.output, HasSubstr("x-beta-d: Delta"));
  EXPECT_EQ(Slung("verify " + kPaper + " --masses 1").exit_code, 0);  // A2 itself is stable
  for (const std::string bad : {" --rate 1 -1 0", " --rate 1 1 1 --leakage 0 0 0"}) {
    const CommandResult run =
        Slung("verify " + kPaper + " --controller disturbance_adaptive" + bad);
    EXPECT_EQ(run.exit_code, 2) << bad << run.output;
  }
  EXPECT_EQ(Slung("verify " + kPaper + " --controller pid").exit_code, 2);
}

// The narrow-band example passes every mass of the default grid and fails the continuum
// certificate, which names a band between the grid points 0.70 and 0.75 kg where A2 (computed
// here) is unstable.
TEST_F(SlungVerifyTest, ContinuumFindsTheBandBetweenGridPoints) {
  const CommandResult grid = Slung("verify " + kNarrowBand);
  EXPECT_EQ(grid.exit_code, 0) << grid.output;
  const CommandResult run = Slung("verify " + kNarrowBand + " --continuum 0:1.5 --out " + Json());
  EXPECT_EQ(run.exit_code, 4) << run.output;
  EXPECT_THAT(run.output, HasSubstr("Overall: PASS"));  // the grid part
  EXPECT_THAT(run.output, HasSubstr("Continuum: FAIL"));
  EXPECT_THAT(run.output, HasSubstr("continuum certificate failed: x-beta: a3*a2*a1"));
  const nlohmann::json cert = ReadJson(Json());
  EXPECT_TRUE(cert["pass"].get<bool>());
  ASSERT_TRUE(cert.contains("continuum"));
  EXPECT_FALSE(cert["continuum"]["pass"].get<bool>());
  const auto schedule = LoadGainSchedule(kNarrowBand);
  int bands = 0;
  for (const auto& c : cert["continuum"]["conditions"]) {
    for (const auto& b : c["failing_bands"]) {
      ++bands;
      const double lo = b["lo"].get<double>(), hi = b["hi"].get<double>();
      EXPECT_GT(lo, 0.70);
      EXPECT_LT(hi, 0.75);
      EXPECT_GT(Abscissa(*schedule, 0.5 * (lo + hi)), 0.0);
    }
  }
  EXPECT_EQ(bands, 2);  // x-beta and y-alpha
}

TEST_F(SlungVerifyTest, ContinuumPassesTable2AwayFromZero) {
  const CommandResult run =
      Slung("verify " + kPaper + " --masses 0.05:1.5:0.05 --continuum 0.05:1.5 --out " + Json());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("Continuum: PASS"));
  const nlohmann::json cert = ReadJson(Json());
  EXPECT_TRUE(cert["continuum"]["pass"].get<bool>());
  EXPECT_EQ(cert["continuum"]["conditions"].size(), 14u);
  EXPECT_EQ(cert["continuum"]["schedule_type"], "paper");
}

// Without the new options the certificate has exactly the keys it always had.
TEST_F(SlungVerifyTest, NoNewKeysWithoutTheOptions) {
  ASSERT_EQ(Slung("verify " + kPaper + " --out " + Json()).exit_code, 4);
  const nlohmann::json cert = ReadJson(Json());
  std::vector<std::string> keys;
  for (const auto& [key, value] : cert.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"masses", "options", "pass", "schedule",
                                            "schedule_file", "slung"}));
}

TEST_F(SlungVerifyTest, BadContinuumOptionsExit2) {
  EXPECT_THAT(ExpectBadInput(kPaper + " --continuum 1.5:0"), HasSubstr("--continuum"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --continuum 1.5:0"), HasSubstr("end must be >= start"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --continuum abc"), HasSubstr("--continuum"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --continuum -1:1"), HasSubstr("--continuum"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --continuum 0:1 --margin -0.5"), HasSubstr("--margin"));
}

TEST_F(SlungVerifyTest, MovingEstimateCommonPForDesignedRateBoundForTable2) {
  const CommandResult designed =
      Slung("verify " + kDesigned + " --moving-estimate 0:1.5 --out " + Json());
  EXPECT_EQ(designed.exit_code, 0) << designed.output;
  EXPECT_THAT(designed.output, HasSubstr("Moving estimate: PASS (any rate)"));
  nlohmann::json cert = ReadJson(Json());
  EXPECT_TRUE(cert["moving_estimate"]["common_pass"].get<bool>());
  EXPECT_TRUE(cert["moving_estimate"]["rate_unbounded"].get<bool>());
  EXPECT_EQ(cert["moving_estimate"]["p"].size(), 10u);

  const CommandResult paper = Slung(
      "verify " + kPaper + " --masses 0.05:1.5:0.05 --moving-estimate 0.05:1.5 --out " + Json());
  EXPECT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_THAT(paper.output, HasSubstr("Moving estimate: rate-limited"));
  cert = ReadJson(Json());
  EXPECT_FALSE(cert["moving_estimate"]["common_pass"].get<bool>());
  EXPECT_GT(cert["moving_estimate"]["certified_rate"].get<double>(), 0.0);
}

TEST_F(SlungVerifyTest, BadMovingEstimateOptionsExit2) {
  EXPECT_THAT(ExpectBadInput(kPaper + " --moving-estimate 1:0"), HasSubstr("--moving-estimate"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --moving-estimate 0:x"), HasSubstr("--moving-estimate"));
}

TEST_F(SlungVerifyTest, ModelUncertaintyPerMass) {
  const CommandResult run =
      Slung("verify " + kDesigned + " --masses 0.5:1:0.5 --margin 0.3 --model-uncertainty --out " +
            Json());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("min omega_att"));
  const nlohmann::json cert = ReadJson(Json());
  ASSERT_EQ(cert["model_uncertainty"]["masses"].size(), 2u);
  for (const auto& m : cert["model_uncertainty"]["masses"]) {
    const double w = m["min_attitude_frequency"].get<double>();
    EXPECT_GT(w, 1.0);
    EXPECT_LT(w, 30.0);  // the scenarios' bandwidth is enough
    EXPECT_LT(m["spectral_abscissa"].get<double>(), -0.3);
    EXPECT_GT(m["cable_length"]["hi"].get<double>(), 1.0);
    EXPECT_LT(m["quadrotor_mass"]["lo"].get<double>(), 1.008);
  }
}

TEST_F(SlungVerifyTest, DiskMarginsPerMass) {
  const CommandResult run =
      Slung("verify " + kPaper + " --masses 0.5:1:0.5 --disk-margins --out " + Json());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("Disk margins"));
  const nlohmann::json cert = ReadJson(Json());
  ASSERT_EQ(cert["disk_margins"].size(), 2u);
  for (const auto& m : cert["disk_margins"]) {
    for (const char* loop : {"thrust", "x_acceleration", "y_acceleration"}) {
      EXPECT_GT(m[loop]["alpha"].get<double>(), 0.0) << loop;
      EXPECT_LT(m[loop]["gain_lower"].get<double>(), 1.0) << loop;
      EXPECT_GT(m[loop]["gain_upper"].get<double>(), 1.0) << loop;
    }
  }
}

// --region-of-attraction: a small empirical run (few flights) writes its JSON with a level
// whose validation round recovered every flight; bad masses and a mass where A2 is not Hurwitz
// (Table 2 at 0 kg, the undamped pendulum) exit 2 naming the option.
TEST_F(SlungVerifyTest, RegionOfAttractionIsEmpiricalAndValidated) {
  const CommandResult run = Slung("verify " + kDesigned +
                                  " --masses 1 --region-of-attraction 1 --roa-directions 4 "
                                  "--roa-validation 8 -j 2 --out " +
                                  Json());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("EMPIRICAL"));
  const nlohmann::json r = ReadJson(Json())["region_of_attraction"];
  EXPECT_TRUE(r["empirical"].get<bool>());
  EXPECT_GT(r["level"].get<double>(), 0.0);
  EXPECT_EQ(r["validation"]["flights"].get<int>(), 8);
  EXPECT_EQ(r["validation"]["failures"].get<int>(), 0);
  EXPECT_EQ(r["p"].size(), 10u);
  for (const char* axis : {"e_x", "e_z", "alpha", "beta"}) {
    EXPECT_GT(r["largest_recovered_offset"][axis]["offset"].get<double>(), 0.0) << axis;
  }
  EXPECT_LT(r["largest_recovered_offset"]["beta"]["offset"].get<double>(), 1.5);
  EXPECT_FALSE(r["largest_recovered_offset"]["beta"]["unbounded"].get<bool>());
  fs::remove(Json());
  EXPECT_THAT(ExpectBadInput(kPaper + " --region-of-attraction -1"),
              HasSubstr("--region-of-attraction"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --region-of-attraction abc"),
              HasSubstr("--region-of-attraction"));
  EXPECT_THAT(ExpectBadInput(kPaper + " --region-of-attraction 0"), HasSubstr("not Hurwitz"));
}

}  // namespace
}  // namespace slung
