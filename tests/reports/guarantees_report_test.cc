// The guarantees section of the reproduce report: the estimate rate against a signal of known
// slope, the section's statements against independent computations (eigenvalues of A2 and of
// the full hover loop built here), and the figure.
#include "reports/guarantees_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "analysis/gnuplot.h"
#include "config/gain_schedule_yaml.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "tests/common/scratch_directory.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

double Abscissa(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff(); }

class GuaranteesTest : public slung::test::ScratchDirectoryTest {
 protected:
  static void SetUpTestSuite() {
    ReproductionOptions options;
    options.cases = {"p2p-1"};
    options.jobs = 1;
    flown_ = new std::vector<ReproductionCase>(RunReproduction(options));
    designed_ =
        LoadGainSchedule(std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/designed.yaml");
    guarantees_ = new Guarantees(ComputeGuarantees(*flown_, designed_, "designed.yaml"));
  }
  static void TearDownTestSuite() {
    delete guarantees_;
    delete flown_;
    designed_.reset();
  }
  static std::vector<ReproductionCase>* flown_;
  static std::shared_ptr<const GainSchedule> designed_;
  static Guarantees* guarantees_;
};

std::vector<ReproductionCase>* GuaranteesTest::flown_ = nullptr;
std::shared_ptr<const GainSchedule> GuaranteesTest::designed_;
Guarantees* GuaranteesTest::guarantees_ = nullptr;

// m̂ = 0.2 t² up to t = 1 s, then constant: the largest difference quotient is on the last
// rising step, (0.2 − 0.2 (1 − h)²)/h = 0.4 − 0.2 h, and m̂ first reaches 0.05 kg at t = 0.5 s.
TEST(MaxEstimateRateTest, DifferenceQuotientOfAKnownSignal) {
  TimeSeries log(2, {"x", "m_hat"});
  const double h = 0.01;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * h;
    const double m = t <= 1.0 ? 0.2 * t * t : 0.2;
    log.Append(t, Eigen::Vector2d(1.0, m));
  }
  const EstimateRate r = MaxEstimateRate(log, 0.05);
  EXPECT_NEAR(r.max_rate, 0.4 - 0.2 * h, 1e-9);
  EXPECT_NEAR(r.at_time, 1.0, 1e-12);
  EXPECT_NEAR(r.inner_time, 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(MaxEstimateRate(log, 1.0).inner_time));
}

// Table 2 has the undamped pendulum at 0 kg (A2 has eigenvalues on the imaginary axis there),
// so neither the grid nor the continuum nor the moving-estimate certificate can include 0 kg,
// and the section says "no" for each; the designed schedule is stable at every grid mass.
TEST_F(GuaranteesTest, VerdictsAgreeWithTheEigenvaluesOfA2) {
  ASSERT_EQ(guarantees_->schedules.size(), 2u);
  const ScheduleGuarantees& table2 = guarantees_->schedules[0];
  const ScheduleGuarantees& designed = guarantees_->schedules[1];
  const double l = guarantees_->nominal.cable_length, g = guarantees_->nominal.gravity;
  EXPECT_GT(Abscissa(ClosedLoopMatrix(table2.schedule->Evaluate(0.0), l, g)), -1e-9);
  EXPECT_FALSE(table2.grid.pass);
  EXPECT_FALSE(table2.continuum.pass);
  EXPECT_FALSE(table2.moving.common_pass);
  EXPECT_FALSE(table2.moving.certified_rate > 0.0);
  for (const MassCertificate& m : designed.grid.masses) {
    EXPECT_LT(Abscissa(ClosedLoopMatrix(designed_->Evaluate(m.payload_mass), l, g)), 0.0);
  }
  EXPECT_TRUE(designed.grid.pass);
  const std::string md = GuaranteesSection(*guarantees_, dir_.string(), false).markdown;
  EXPECT_NE(md.find("| 2. Stable at every mass of [0, 1.5] kg (continuum) | **no**"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 3. Stable while m̂(t) moves in [0, 1.5] kg | **no**"), std::string::npos);
}

// Row 4: at the worst mass the full loop is stable just above the stated bandwidth and not just
// below it, and at the flown 30 rad/s it is stable at every mass of the grid.
TEST_F(GuaranteesTest, BandwidthRowIsBracketedByTheFullLoop) {
  for (const ScheduleGuarantees& s : guarantees_->schedules) {
    const UncertaintyRow* worst = &s.uncertainty.front();
    for (const UncertaintyRow& r : s.uncertainty) {
      FullLoopParameters p = guarantees_->nominal;
      p.payload_mass = r.payload_mass;
      EXPECT_LT(Abscissa(FullHoverLoopMatrix(s.schedule->Evaluate(r.payload_mass), p)), 0.0)
          << s.name << " at " << r.payload_mass << " kg";
      if (r.min_attitude_frequency > worst->min_attitude_frequency) worst = &r;
    }
    FullLoopParameters p = guarantees_->nominal;
    p.payload_mass = worst->payload_mass;
    const PositionGains gains = s.schedule->Evaluate(worst->payload_mass);
    p.attitude_frequency = 1.01 * worst->min_attitude_frequency;
    EXPECT_LT(Abscissa(FullHoverLoopMatrix(gains, p)), 0.0) << s.name;
    p.attitude_frequency = 0.99 * worst->min_attitude_frequency;
    EXPECT_GT(Abscissa(FullHoverLoopMatrix(gains, p)), 0.0) << s.name;
  }
}

// The rate the section quotes is that of the flown log, and the estimate starts below 0.05 kg.
TEST_F(GuaranteesTest, RatesAreThoseOfTheFlownLogs) {
  ASSERT_EQ(guarantees_->rates.size(), flown_->size());
  const TimeSeries& log = flown_->front().var_param.result.log;
  const int c = log.ColumnIndex("m_hat");
  double largest = 0.0;
  for (int k = 1; k < log.size(); ++k) {
    largest = std::max(
        largest, std::abs(log.value(k, c) - log.value(k - 1, c)) / (log.time(k) - log.time(k - 1)));
  }
  EXPECT_DOUBLE_EQ(guarantees_->rates.front().max_rate, largest);
  EXPECT_GT(guarantees_->rates.front().inner_time, 0.0);
}

TEST_F(GuaranteesTest, FigureIsWrittenUnderTheReportDirectory) {
  if (!IsGnuplotAvailable()) GTEST_SKIP() << "gnuplot not available";
  const ReportSection section = GuaranteesSection(*guarantees_, dir_.string(), true);
  ASSERT_EQ(section.figures.size(), 1u) << section.markdown;
  EXPECT_GT(fs::file_size(dir_ / section.figures[0].path), 1000u);
}

// Any number of designed schedules, one column each after Table 2's, in the order given.
TEST_F(GuaranteesTest, OneColumnPerDesignedSchedule) {
  const Guarantees two = ComputeGuarantees(
      *flown_, {{"first.yaml", designed_},
                {"second.yaml", flown_->front().var_param.scenario.gain_schedule}});
  ASSERT_EQ(two.schedules.size(), 3u);
  EXPECT_EQ(two.schedules[1].name, "first.yaml");
  EXPECT_EQ(two.schedules[1].grid.pass, guarantees_->schedules[1].grid.pass);
  EXPECT_EQ(two.schedules[1].grid.masses.back().spectral_abscissa,
            guarantees_->schedules[1].grid.masses.back().spectral_abscissa);
  // The second is Table 2 again: the same verdicts as Table 2's own column.
  EXPECT_EQ(two.schedules[2].grid.masses.back().spectral_abscissa,
            two.schedules[0].grid.masses.back().spectral_abscissa);
  EXPECT_EQ(two.schedules[2].continuum.pass, two.schedules[0].continuum.pass);
  const std::string md = GuaranteesSection(two, dir_.string(), false).markdown;
  EXPECT_NE(md.find("| guarantee | Table 2 | first.yaml | second.yaml |"), std::string::npos) << md;
}

TEST(GuaranteesInputTest, BadOptionsAreRefused) {
  EXPECT_THROW(ComputeGuarantees({}, nullptr, ""), std::invalid_argument);
  EXPECT_THROW(ComputeGuarantees({}, std::vector<NamedSchedule>{}), std::invalid_argument);
}

}  // namespace
}  // namespace slung
