#include "stability/stability_certificate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "systems/controllers/paper_gain_schedule.h"
#include "tests/stability/reference_closed_loop.h"

namespace slung {
namespace {

class ConstantSchedule final : public GainSchedule {
 public:
  explicit ConstantSchedule(const PositionGains& k) : k_(k) {}
  PositionGains Evaluate(double) const override { return k_; }
  std::unique_ptr<GainSchedule> Clone() const override {
    return std::make_unique<ConstantSchedule>(k_);
  }
  std::string description() const override { return "constant"; }

 private:
  PositionGains k_;
};

TEST(StabilityCertificateTest, PaperScheduleIsTable2) {
  const PaperGainSchedule paper;
  for (double m = 0.0; m <= 2.0; m += 0.25) {
    const PositionGains a = paper.Evaluate(m), b = testing::Table2Gains(m);
    EXPECT_LT((a.kpq - b.kpq).norm() + (a.kdq - b.kdq).norm() + (a.kpl - b.kpl).norm() +
                  (a.kdl - b.kdl).norm() + std::abs(a.km - b.km),
              1e-14);
  }
}

// Table 2 over 0–1.5 kg. Prediction from the closed form (docs/stability.md): every condition
// but Δ3 is positive for 0 ≤ m < 5, and Δ3 = w m[(0.6(5 − m) + 2m)(7.6 − 1.92m) + 1.2 w (5 − m)]
// with w = g/L is positive for 0 < m ≤ 1.5 and zero at m = 0, where the unforced swing is
// undamped (K_pL = K_dL = 0, λ = ±i√(g/L)).
TEST(StabilityCertificateTest, Table2FromZeroToOneAndAHalfKilograms) {
  const PaperGainSchedule paper;
  const std::vector<double> masses = ParseMassRange("0:1.5:0.1");
  ASSERT_EQ(masses.size(), 16u);
  const StabilityCertificate cert = CertifyGainSchedule(paper, masses, CertificateOptions{});
  EXPECT_FALSE(cert.pass);
  ASSERT_EQ(cert.masses.size(), 16u);
  const double w = 9.81;
  for (const MassCertificate& c : cert.masses) {
    const double m = c.payload_mass;
    const double delta3 = w * m * ((0.6 * (5 - m) + 2 * m) * (7.6 - 1.92 * m) + 1.2 * w * (5 - m));
    EXPECT_NEAR(c.conditions[5].value, delta3, 1e-9 * (1.0 + delta3)) << m;
    EXPECT_NEAR(c.conditions[11].value, delta3, 1e-9 * (1.0 + delta3)) << m;
    if (m == 0.0) {
      EXPECT_FALSE(c.pass);
      EXPECT_FALSE(c.routh_hurwitz_pass);
      EXPECT_NEAR(c.spectral_abscissa, 0.0, 1e-9);
      EXPECT_FALSE(c.lyapunov.unique);
    } else {
      EXPECT_TRUE(c.pass) << m;
      EXPECT_LT(c.spectral_abscissa, 0.0);
      ASSERT_TRUE(c.lyapunov.unique);
      EXPECT_GT(c.lyapunov.min_eigenvalue, 0.0);
      EXPECT_LE(c.lyapunov.residual_norm, 1e-9);
      EXPECT_LT(c.estimator_spectral_abscissa, 0.0);
    }
    ASSERT_EQ(c.eigenvalues.size(), 10);
    for (Eigen::Index i = 1; i < 10; ++i) {
      EXPECT_GE(c.eigenvalues(i - 1).real(), c.eigenvalues(i).real());
    }
    EXPECT_EQ(c.eigenvalues(0).real(), c.spectral_abscissa);
  }
  // Masses from 0.1 kg on pass on their own.
  const StabilityCertificate heavier =
      CertifyGainSchedule(paper, ParseMassRange("0.1:1.5:0.1"), CertificateOptions{});
  EXPECT_TRUE(heavier.pass);
}

// Beyond 1.5 kg: Δ3/(w m) = (3 + 1.4m)(7.6 − 1.92m) + 1.2w(5 − m) is a quadratic in m whose
// positive root m* ≈ 4.38 kg is where Table 2 stops being stabilising (a swing pair crosses
// the imaginary axis), before K_dq reaches zero at 5 kg.
TEST(StabilityCertificateTest, Table2LosesStabilityAtTheRootOfDelta3) {
  const double w = 9.81;
  const double qa = -1.4 * 1.92, qb = 1.4 * 7.6 - 3.0 * 1.92 - 1.2 * w, qc = 3.0 * 7.6 + 6.0 * w;
  const double m_star = (-qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  ASSERT_GT(m_star, 4.0);
  ASSERT_LT(m_star, 5.0);
  const PaperGainSchedule paper;
  const StabilityCertificate below = CertifyGainSchedule(paper, {m_star - 0.01}, {});
  const StabilityCertificate above = CertifyGainSchedule(paper, {m_star + 0.01}, {});
  EXPECT_TRUE(below.pass);
  EXPECT_FALSE(above.pass);
  EXPECT_LT(below.masses[0].spectral_abscissa, 0.0);
  EXPECT_GT(above.masses[0].spectral_abscissa, 0.0);
  EXPECT_FALSE(above.masses[0].conditions[5].pass);
  EXPECT_TRUE(above.masses[0].conditions[4].pass);
}

TEST(StabilityCertificateTest, MarginDecidesPass) {
  const PaperGainSchedule paper;
  const StabilityCertificate base = CertifyGainSchedule(paper, {1.0}, CertificateOptions{});
  const double abscissa = base.masses[0].spectral_abscissa;
  ASSERT_LT(abscissa, 0.0);
  CertificateOptions options;
  options.margin = -abscissa * 0.99;
  EXPECT_TRUE(CertifyGainSchedule(paper, {1.0}, options).pass);
  options.margin = -abscissa * 1.01;
  const StabilityCertificate strict = CertifyGainSchedule(paper, {1.0}, options);
  EXPECT_FALSE(strict.pass);
  EXPECT_TRUE(strict.masses[0].routh_hurwitz_pass);
}

TEST(StabilityCertificateTest, NegativePositionGainFails) {
  PositionGains k = testing::Table2Gains(1.0);
  k.kpq(0) = -0.5;
  const StabilityCertificate cert =
      CertifyGainSchedule(ConstantSchedule(k), {0.5, 1.0}, CertificateOptions{});
  EXPECT_FALSE(cert.pass);
  for (const auto& c : cert.masses) {
    EXPECT_FALSE(c.pass);
    EXPECT_FALSE(c.routh_hurwitz_pass);
    EXPECT_GT(c.spectral_abscissa, 0.0);
    EXPECT_FALSE(c.conditions[3].pass);  // x-beta: a0 = (g/L) kpq_x
    EXPECT_LT(c.lyapunov.min_eigenvalue, 0.0);
  }
  const std::string text = FormatCertificateText(cert);
  EXPECT_NE(text.find("x-beta: a0"), std::string::npos);
  EXPECT_NE(text.find("Overall: FAIL"), std::string::npos);
}

TEST(StabilityCertificateTest, SwingCouplingAloneCanFail) {
  // All gains positive, but a heavy position damping with a stiff swing gain breaks Δ3:
  // (k_d + k_dL)(k_d k_pL − k_dL k_p) + w k_d k_dL < 0 needs k_d k_pL < k_dL k_p.
  PositionGains k = testing::Table2Gains(1.0);
  k.kpq(1) = 8.0;
  k.kdq(1) = 0.1;
  k.kpl(0) = 0.1;
  k.kdl(0) = 5.0;
  const StabilityCertificate cert = CertifyGainSchedule(ConstantSchedule(k), {1.0}, {});
  EXPECT_FALSE(cert.pass);
  EXPECT_FALSE(cert.masses[0].conditions[11].pass);  // y-alpha: Δ3
  EXPECT_GT(cert.masses[0].spectral_abscissa, 0.0);
}

TEST(StabilityCertificateTest, JsonAndText) {
  const PaperGainSchedule paper;
  const StabilityCertificate cert = CertifyGainSchedule(paper, {0.0, 0.5}, CertificateOptions{});
  const nlohmann::json j = CertificateToJson(cert);
  EXPECT_EQ(j["schedule"], "paper Table 2");
  EXPECT_EQ(j["pass"], false);
  ASSERT_EQ(j["masses"].size(), 2u);
  EXPECT_TRUE(j["masses"][0]["lyapunov"]["min_eigenvalue"].is_null());
  EXPECT_EQ(j["masses"][0]["lyapunov"]["unique"], false);
  EXPECT_EQ(j["masses"][1]["pass"], true);
  EXPECT_EQ(j["masses"][1]["routh_hurwitz"].size(), 14u);
  EXPECT_EQ(j["masses"][1]["eigenvalues"].size(), 10u);
  EXPECT_DOUBLE_EQ(j["masses"][1]["gains"]["kpl"][0].get<double>(), 16.0 * 0.5 / 5.0);
  // Parses back (no NaN literals).
  const nlohmann::json reparsed = nlohmann::json::parse(j.dump());
  EXPECT_EQ(reparsed, j);
  const std::string text = FormatCertificateText(cert);
  EXPECT_NE(text.find("paper Table 2"), std::string::npos);
  EXPECT_NE(text.find("not unique"), std::string::npos);
  // Every column of the table is explained above it.
  EXPECT_NE(text.find("residual = ||A2^T P2 + P2 A2 + I||_F"), std::string::npos);
  EXPECT_NE(text.find("est. loop abs. = max Re(lambda) of the 11x11 loop"), std::string::npos);
  EXPECT_NE(text.find("Overall: FAIL"), std::string::npos);
}

TEST(StabilityCertificateTest, RejectsBadInput) {
  const PaperGainSchedule paper;
  EXPECT_THROW(CertifyGainSchedule(paper, {}, {}), std::invalid_argument);
  EXPECT_THROW(CertifyGainSchedule(paper, {-0.1}, {}), std::invalid_argument);
  CertificateOptions bad;
  bad.margin = -1.0;
  EXPECT_THROW(CertifyGainSchedule(paper, {1.0}, bad), std::invalid_argument);
}

TEST(ParseMassRangeTest, Ranges) {
  const auto a = ParseMassRange("0:1.5:0.1");
  ASSERT_EQ(a.size(), 16u);
  EXPECT_EQ(a.front(), 0.0);
  EXPECT_EQ(a.back(), 1.5);
  EXPECT_NEAR(a[7], 0.7, 1e-15);
  const auto b = ParseMassRange("0:1:0.3");
  ASSERT_EQ(b.size(), 4u);
  EXPECT_NEAR(b.back(), 0.9, 1e-15);
  EXPECT_EQ(ParseMassRange("0.5"), std::vector<double>{0.5});
  EXPECT_EQ(ParseMassRange("1:1:0.1"), std::vector<double>{1.0});
  EXPECT_EQ(ParseMassRange("1e-1:2e-1:1e-1").size(), 2u);
}

TEST(ParseMassRangeTest, ClearErrors) {
  auto message = [](const char* spec) {
    try {
      ParseMassRange(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("0:1").find("expected \"a:b:step\""), std::string::npos);
  EXPECT_NE(message("0:1:0.1:2").find("expected"), std::string::npos);
  EXPECT_NE(message("x:1:0.1").find("start \"x\" is not a finite number"), std::string::npos);
  EXPECT_NE(message("0:1kg:0.1").find("end \"1kg\""), std::string::npos);
  EXPECT_NE(message("0:1:").find("step \"\""), std::string::npos);
  EXPECT_NE(message("-1:1:0.5").find("start must be >= 0"), std::string::npos);
  EXPECT_NE(message("1:0:0.1").find("end must be >= start"), std::string::npos);
  EXPECT_NE(message("0:1:0").find("step must be > 0"), std::string::npos);
  EXPECT_NE(message("0:1:-0.1").find("step must be > 0"), std::string::npos);
  EXPECT_NE(message("0:1:1e-9").find("more than 100000"), std::string::npos);
  EXPECT_NE(message("").find("start"), std::string::npos);
  EXPECT_NE(message("nan:1:0.1").find("not a finite number"), std::string::npos);
}

}  // namespace
}  // namespace slung
