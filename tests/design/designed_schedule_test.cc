// The shipped examples/schedules/designed.yaml: certified over 0-1.5 kg with the design's
// margin, consistent with the DESIGN.yaml that produced it, and meeting the design target on
// the paper's four cases.
#include <gtest/gtest.h>

#include "config/design_config.h"
#include "config/gain_schedule_yaml.h"
#include "design/gain_schedule_design.h"
#include "slung_source_paths.h"
#include "stability/stability_certificate.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

const std::string kRoot = SLUNG_SOURCE_DIR;

class DesignedScheduleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = LoadDesignConfig(kRoot + "/examples/designs/default.yaml");
    loaded_ = LoadGainSchedule(kRoot + "/examples/schedules/designed.yaml");
    schedule_ = dynamic_cast<const KnotGainSchedule*>(loaded_.get());
    ASSERT_NE(schedule_, nullptr);
  }
  DesignConfig config_;
  std::unique_ptr<GainSchedule> loaded_;
  const KnotGainSchedule* schedule_ = nullptr;
};

TEST_F(DesignedScheduleTest, CertifiedOverTheWholeRangeWithTheMargin) {
  CertificateOptions options;
  options.margin = config_.margin;
  const StabilityCertificate cert =
      CertifyGainSchedule(*schedule_, ParseMassRange("0:1.5:0.01"), options);
  EXPECT_TRUE(cert.pass) << FormatCertificateText(cert);
  // Table 2 is not: its swing gains vanish at m = 0.
  EXPECT_FALSE(
      CertifyGainSchedule(PaperGainSchedule(), ParseMassRange("0:1.5:0.01"), options).pass);
}

TEST_F(DesignedScheduleTest, MatchesItsDesignConfig) {
  ASSERT_EQ(schedule_->knots().size(), config_.knots.size());
  EXPECT_EQ(schedule_->interpolation(), config_.interpolation);
  const ScheduleParametrization param(config_);
  const Eigen::VectorXd x = param.FromSchedule(*schedule_);  // clamps into the bounds
  const KnotGainSchedule round_trip = param.ToSchedule(x);
  for (size_t k = 0; k < config_.knots.size(); ++k) {
    EXPECT_EQ(schedule_->knots()[k].mass, config_.knots[k]);
    const PositionGainVector a = ToVector(schedule_->knots()[k].gains);
    const PositionGainVector b = ToVector(round_trip.knots()[k].gains);
    // Unchanged by clamping: every gain lies within its configured bounds.
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff()) << k;
  }
}

TEST_F(DesignedScheduleTest, LowersThePaperCasesSummedIaeByFortyPercentWithinThrust) {
  ASSERT_EQ(config_.report_scenarios.size(), 4u);
  const auto designed = FlyCases(*schedule_, config_.report_scenarios, {}, config_.log_period, 0);
  const auto paper =
      FlyCases(PaperGainSchedule(), config_.report_scenarios, {}, config_.log_period, 0);
  double designed_total = 0.0, paper_total = 0.0;
  for (size_t i = 0; i < designed.size(); ++i) {
    ASSERT_FALSE(designed[i].failed) << designed[i].failure;
    ASSERT_FALSE(paper[i].failed) << paper[i].failure;
    designed_total += designed[i].iae.sum();
    paper_total += paper[i].iae.sum();
    EXPECT_LE(designed[i].max_thrust, config_.max_thrust) << designed[i].scenario;
  }
  EXPECT_LE(designed_total, 0.6 * paper_total)
      << "designed " << designed_total << ", Table 2 " << paper_total;
}

}  // namespace
}  // namespace slung
