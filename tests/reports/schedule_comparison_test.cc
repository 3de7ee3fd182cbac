// The design section of the reproduce report: its numbers against independent computations
// (full 10×10 A2 eigenvalues, a separately flown scenario, sums of the rows), the Table 2
// failure at 0 kg, thread-count independence and the figures.
#include "reports/schedule_comparison.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "analysis/gnuplot.h"
#include "analysis/metrics.h"
#include "closed_loop/scenario_runner.h"
#include "common/string_format.h"
#include "config/gain_schedule_yaml.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

class ScheduleComparisonTest : public slung::test::ScratchDirectoryTest {
 protected:
  static void SetUpTestSuite() {
    ReproductionOptions options;
    options.cases = {"p2p-1", "helix-0.5"};
    options.jobs = 2;
    flown_ = new std::vector<ReproductionCase>(RunReproduction(options));
    designed_ =
        LoadGainSchedule(std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml");
    ScheduleComparisonOptions compare;
    compare.jobs = 2;
    comparison_ =
        new ScheduleComparison(CompareSchedules(*flown_, designed_, "designed.yaml", compare));
  }
  static void TearDownTestSuite() {
    delete comparison_;
    delete flown_;
    designed_.reset();
  }

  static std::vector<ReproductionCase>* flown_;
  static std::shared_ptr<const GainSchedule> designed_;
  static ScheduleComparison* comparison_;
};

std::vector<ReproductionCase>* ScheduleComparisonTest::flown_ = nullptr;
std::shared_ptr<const GainSchedule> ScheduleComparisonTest::designed_;
ScheduleComparison* ScheduleComparisonTest::comparison_ = nullptr;

// Every abscissa on the grid is the largest real part of the eigenvalues of the full 10×10
// A2 (not the block decomposition the certificate uses), and the margin the section prints is
// the negative of their maximum.
TEST_F(ScheduleComparisonTest, MarginIsMinusTheMaxRealEigenvalueOfA2) {
  const ScheduleComparison& c = *comparison_;
  ASSERT_EQ(c.masses.size(), 151u);
  EXPECT_DOUBLE_EQ(c.masses.front(), 0.0);
  EXPECT_NEAR(c.masses.back(), 1.5, 1e-12);
  double worst = -1e300;
  for (size_t i = 0; i < c.masses.size(); ++i) {
    for (int s = 0; s < 2; ++s) {
      const GainSchedule& schedule = s == 0 ? *c.reference : *designed_;
      const ScheduleStability& st = s == 0 ? c.reference_stability : c.designed_stability;
      const Matrix10d a = ClosedLoopMatrix(schedule.Evaluate(c.masses[i]), 1.0, 9.81);
      const double abscissa = a.eigenvalues().real().maxCoeff();
      EXPECT_NEAR(st.certificate.masses[i].spectral_abscissa, abscissa, 1e-9) << c.masses[i];
      if (s == 1) worst = std::max(worst, abscissa);
    }
  }
  EXPECT_NEAR(c.designed_stability.max_abscissa, worst, 1e-9);
  EXPECT_LT(worst, 0.0);
  EXPECT_TRUE(c.designed_stability.failed_masses.empty());
  const ReportSection section = ScheduleComparisonSection(c, dir_.string(), false);
  EXPECT_NE(section.markdown.find("**Designed: certified** at all 151 masses of 0–1.5 kg; margin "
                                  "−max Re λ(A2) = " +
                                  StrFormat("%.4f", -worst) + " 1/s"),
            std::string::npos)
      << section.markdown;
}

// Table 2 has zero swing gains at 0 kg: A2 has the undamped pendulum pair ±i√(g/L) there, so
// the certificate over 0–1.5 kg fails at 0 kg, and the section says so with that explanation.
TEST_F(ScheduleComparisonTest, TableTwoFailsAtZeroMassAndTheSectionSaysWhy) {
  const ScheduleComparison& c = *comparison_;
  const ScheduleStability& t2 = c.reference_stability;
  ASSERT_FALSE(t2.failed_masses.empty());
  EXPECT_DOUBLE_EQ(t2.failed_masses.front(), 0.0);
  EXPECT_FALSE(t2.certificate.masses[0].pass);
  const Eigen::VectorXcd e = ClosedLoopMatrix(c.reference->Evaluate(0.0), 1.0, 9.81).eigenvalues();
  int on_axis = 0;
  for (int i = 0; i < e.size(); ++i) {
    if (std::abs(e[i].real()) < 1e-9 && std::abs(std::abs(e[i].imag()) - std::sqrt(9.81)) < 1e-9)
      ++on_axis;
  }
  EXPECT_EQ(on_axis, 4);  // ±i√(g/L) in the x–β and the y–α block
  EXPECT_NEAR(t2.max_abscissa, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(t2.worst_mass, 0.0);
  // Every other mass of the grid passes, with a positive margin there.
  for (size_t i = 1; i < c.masses.size(); ++i) EXPECT_TRUE(t2.certificate.masses[i].pass);
  EXPECT_LT(t2.max_abscissa_where_passing, 0.0);
  const std::string md = ScheduleComparisonSection(c, dir_.string(), false).markdown;
  EXPECT_NE(md.find("**Table 2: NOT certified** over 0–1.5 kg: it fails at 1 of 151 masses "
                    "(m_p = 0 kg)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("0 ± " + StrFormat("%.4g", std::sqrt(9.81)) + "i 1/s"), std::string::npos);
  EXPECT_NE(md.find("pendulum mode is undamped"), std::string::npos);
  EXPECT_NE(md.find("| 0 | " + StrFormat("%.4f", 0.0) + " | **FAIL** |"), std::string::npos);
}

// Table 2's IAE are the reproduction's var-param flights; the designed IAE equal a flight of
// the same scenario with the schedule swapped, flown here through RunScenario; the totals and
// the reduction are the sums of the rows.
TEST_F(ScheduleComparisonTest, IaeRowsMatchIndependentFlightsAndTotalsAreTheirSums) {
  const ScheduleComparison& c = *comparison_;
  ASSERT_EQ(c.cases.size(), 2u);
  double reference = 0.0, designed = 0.0;
  for (size_t i = 0; i < c.cases.size(); ++i) {
    const ReproductionCase& rc = (*flown_)[i];
    const ScheduleCaseIae& row = c.cases[i];
    EXPECT_EQ(row.name, rc.paper.name);
    EXPECT_FALSE(row.designed_failed) << row.designed_failure;
    EXPECT_DOUBLE_EQ(row.reference_iae[0], rc.var_param.metrics.x.iae);
    EXPECT_DOUBLE_EQ(row.reference_iae[4], rc.var_param.metrics.beta.iae);
    Scenario s = MakePaperScenario(rc.paper, ControllerType::kVarParam);
    s.gain_schedule = designed_;
    const FlightResult flight = RunScenario(s);
    const RunMetrics m = ComputeRunMetrics(flight.log);
    const double expected[5] = {m.x.iae, m.y.iae, m.z.iae, m.alpha.iae, m.beta.iae};
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(row.designed_iae[k], expected[k], 1e-9 * expected[k]) << row.name << " " << k;
    }
    EXPECT_NEAR(row.designed_max_thrust, flight.log.Column("thrust").maxCoeff(), 1e-9);
    reference += row.reference_iae.sum();
    designed += row.designed_iae.sum();
  }
  EXPECT_NEAR(c.reference_total_iae, reference, 1e-12 * reference);
  EXPECT_NEAR(c.designed_total_iae, designed, 1e-12 * designed);
  EXPECT_NEAR(c.iae_reduction, 1.0 - designed / reference, 1e-12);
  // The shipped design lowers the summed IAE on these cases (docs/design.md: 45.5 % on four).
  EXPECT_GT(c.iae_reduction, 0.3);
  const std::string md = ScheduleComparisonSection(c, dir_.string(), false).markdown;
  EXPECT_NE(md.find("Table 2 " + StrFormat("%.4f", reference) + ", designed " +
                    StrFormat("%.4f", designed) + ": **" +
                    StrFormat("%.1f", 100.0 * (1.0 - designed / reference)) + " % lower**"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| p2p-1 | designed | " + StrFormat("%.4f", c.cases[0].designed_iae[0]) + " |"),
            std::string::npos);
}

TEST_F(ScheduleComparisonTest, ResultDoesNotDependOnThreadCount) {
  ScheduleComparisonOptions one;
  one.jobs = 1;
  const ScheduleComparison serial = CompareSchedules(*flown_, designed_, "designed.yaml", one);
  EXPECT_EQ(ScheduleComparisonSection(serial, dir_.string(), false).markdown,
            ScheduleComparisonSection(*comparison_, dir_.string(), false).markdown);
}

TEST_F(ScheduleComparisonTest, FiguresAreWrittenUnderTheReportDirectory) {
  if (!IsGnuplotAvailable()) GTEST_SKIP() << "gnuplot not available";
  const ReportSection section = ScheduleComparisonSection(*comparison_, dir_.string(), true);
  ASSERT_EQ(section.figures.size(), 3u) << section.markdown;
  for (const ReportFigure& f : section.figures) {
    EXPECT_EQ(f.path.rfind("figures/design-", 0), 0u) << f.path;
    EXPECT_GT(fs::file_size(dir_ / f.path), 1000u) << f.path;
  }
  const ReportSection none = ScheduleComparisonSection(*comparison_, dir_.string(), false);
  EXPECT_TRUE(none.figures.empty());
  EXPECT_NE(none.markdown.find("not requested"), std::string::npos);
}

TEST(ScheduleComparisonInputTest, BadInputAndSkippedSection) {
  EXPECT_THROW(
      CompareSchedules(
          {}, LoadGainSchedule(std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml"),
          "x"),
      std::invalid_argument);
  const ReportSection skipped = SkippedScheduleComparisonSection("no file here");
  EXPECT_EQ(skipped.title, kScheduleComparisonTitle);
  EXPECT_NE(skipped.markdown.find("**Skipped:** no file here."), std::string::npos);
  EXPECT_TRUE(skipped.figures.empty());
}

}  // namespace
}  // namespace slung
