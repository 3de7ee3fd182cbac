// The continuum certificate: gain polynomials of each schedule type, σ-shifted Routh–Hurwitz
// conditions against eigenvalues, enclosures against dense sampling, and a schedule that is
// stable at every grid mass but not between two of them.
#include "stability/continuum_certificate.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "config/gain_schedule_yaml.h"
#include "slung_source_paths.h"
#include "stability/closed_loop_matrix.h"
#include "stability/stability_certificate.h"
#include "systems/controllers/knot_gain_schedule.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

constexpr double kG = 9.81;
const std::string kSchedules = std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/";

PositionGains Uniform(double k, double d, double kl, double dl) {
  PositionGains g;
  g.kpq << k, k, 6.0;
  g.kdq << d, d, 7.0;
  g.kpl << kl, kl;
  g.kdl << dl, dl;
  g.km = 1.0 / 3.0;
  return g;
}

// Stable at 0.70 and 0.75 kg; the straight line between the two knots crosses a region where
// Δ3 = w[(d + d_L)(d k_L − d_L k) + w d d_L] < 0: k grows 0.5 → 8 while d_L falls 4 → 0.1, so
// their product peaks inside, at about 0.7196–0.7204 kg, between the 0.05 kg grid points.
KnotGainSchedule NarrowBandSchedule() {
  const PositionGains a = Uniform(0.5, 0.5, 1.0, 4.0), b = Uniform(8.0, 2.0, 1.0, 0.1);
  return KnotGainSchedule({{0.0, a}, {0.70, a}, {0.75, b}, {1.5, b}},
                          KnotGainSchedule::Interpolation::kPiecewiseLinear);
}

// Hurwitz conditions of det(μI − (A + σI)) = p(μ − σ), from the block's eigenvalues (Vieta):
// independent of the closed forms the certificate uses.
std::vector<double> ShiftedConditionsFromEigenvalues(const PositionGains& g, double sigma) {
  std::vector<double> out;
  for (const Eigen::Matrix4d& block : {XBetaBlock(g, 1.0, kG), YAlphaBlock(g, 1.0, kG)}) {
    const Eigen::Vector4cd ev = block.eigenvalues();
    std::complex<double> c[5] = {1.0, 0.0, 0.0, 0.0, 0.0};  // Π(μ − (λ_i + σ)), c[k] ~ μ^(4−k)
    for (int i = 0; i < 4; ++i) {
      const std::complex<double> r = ev(i) + sigma;
      for (int k = i + 1; k >= 1; --k) c[k] -= r * c[k - 1];
    }
    const double b3 = c[1].real(), b2 = c[2].real(), b1 = c[3].real(), b0 = c[4].real();
    for (double v : {b3, b2, b1, b0, b3 * b2 - b1, b3 * b2 * b1 - b1 * b1 - b3 * b3 * b0}) {
      out.push_back(v);
    }
  }
  out.push_back(g.kdq(2) - 2.0 * sigma);
  out.push_back(g.kpq(2) - sigma * g.kdq(2) + sigma * sigma);
  return out;
}

double Abscissa(const GainSchedule& s, double m) {
  return ClosedLoopMatrix(s.Evaluate(m), 1.0, kG).eigenvalues().real().maxCoeff();
}

std::vector<std::unique_ptr<GainSchedule>> AllTypes() {
  std::vector<std::unique_ptr<GainSchedule>> s;
  s.push_back(std::make_unique<PaperGainSchedule>());
  s.push_back(LoadGainSchedule(kSchedules + "unstable-example.yaml"));  // linear knots
  s.push_back(LoadGainSchedule(kSchedules + "designed.yaml"));          // monotone cubic
  s.push_back(std::make_unique<KnotGainSchedule>(NarrowBandSchedule()));
  return s;
}

TEST(ContinuumCertificateTest, PiecePolynomialsEncloseTheScheduleAsEvaluated) {
  for (const auto& schedule : AllTypes()) {
    // Pieces of [0, 1.6]: split at the knots (and beyond the last one, constant).
    for (const auto& [lo, hi] : CertifyContinuum(*schedule, {0.0, 1.6}).pieces) {
      const std::vector<IntervalPolynomial> g = PieceGainPolynomials(*schedule, lo, hi);
      for (int i = 0; i <= 50; ++i) {
        const double s = i / 50.0;
        const PositionGainVector v = ToVector(schedule->Evaluate(lo + (hi - lo) * s));
        for (int c = 0; c < 10; ++c) {
          const Interval e = g[c].Evaluate(Interval(s));
          // Evaluate() rounds (and rounds m = lo + (hi − lo)s); the enclosure is of the exact
          // piece, so they agree to rounding.
          EXPECT_NEAR(v(c), e.Mid(), 1e-12 * (1.0 + std::abs(v(c))))
              << schedule->description() << " m = " << lo + (hi - lo) * s << " gain " << c;
          EXPECT_LE(e.hi - e.lo, 1e-13 * (1.0 + std::abs(v(c))));
        }
      }
    }
  }
}

TEST(ContinuumCertificateTest, ShiftedConditionsAgreeWithEigenvalues) {
  const auto schedules = AllTypes();
  for (double sigma : {0.0, 0.2, 0.5}) {
    for (const auto& schedule : schedules) {
      for (int i = 0; i <= 30; ++i) {
        const double m = 0.05 * i;
        const std::vector<IntervalPolynomial> conditions =
            ShiftedHurwitzConditions(PieceGainPolynomials(*schedule, m, m), 1.0, kG, sigma);
        const std::vector<double> reference =
            ShiftedConditionsFromEigenvalues(schedule->Evaluate(m), sigma);
        ASSERT_EQ(conditions.size(), reference.size());
        bool all_positive = true;
        for (size_t c = 0; c < conditions.size(); ++c) {
          const double v = conditions[c].Evaluate(Interval(0.0)).Mid();
          // Δ2, Δ3 cancel: compare on the scale of their terms (the conditions before them).
          const int k = static_cast<int>(c % 6);
          const double scale = c >= 12 ? 1.0
                               : k < 4 ? std::abs(reference[c])
                                       : std::pow(std::abs(reference[c - k]) + 1.0, 2) *
                                             (std::abs(reference[c - k + 1]) + 1.0) *
                                             (std::abs(reference[c - k + 2]) + 1.0);
          EXPECT_NEAR(v, reference[c], 1e-9 * (1.0 + scale))
              << schedule->description() << " m = " << m << " condition " << c;
          all_positive = all_positive && v > 0.0;
        }
        const double abscissa = Abscissa(*schedule, m);
        if (std::abs(abscissa + sigma) > 1e-6) {
          EXPECT_EQ(all_positive, abscissa < -sigma) << schedule->description() << " m = " << m;
        }
      }
    }
  }
}

// Each condition's enclosure of its minimum brackets the minimum over a dense grid of the
// same condition computed from eigenvalues.
TEST(ContinuumCertificateTest, MinimaAgainstDenseSampling) {
  for (const auto& schedule : AllTypes()) {
    for (double sigma : {0.0, 0.3}) {
      const ContinuumCertificate cert = CertifyContinuum(*schedule, {0.05, 1.5, 1.0, kG, sigma});
      std::vector<double> sampled(14, INFINITY);
      constexpr int kSamples = 6000;
      for (int i = 0; i <= kSamples; ++i) {
        const double m = 0.05 + 1.45 * i / kSamples;
        const std::vector<double> v =
            ShiftedConditionsFromEigenvalues(schedule->Evaluate(m), sigma);
        for (int c = 0; c < 14; ++c) sampled[c] = std::min(sampled[c], v[c]);
      }
      for (int c = 0; c < 14; ++c) {
        const ContinuumCondition& k = cert.conditions[c];
        const double tol = 1e-7 * (1.0 + std::abs(sampled[c]));
        EXPECT_LE(k.minimum.lo, sampled[c] + tol) << schedule->description() << " " << k.name;
        // The proven upper end is a value at argmin_mass: the reference there agrees, and no
        // sample lies below it by more than the enclosure's tolerance.
        const double at =
            ShiftedConditionsFromEigenvalues(schedule->Evaluate(k.argmin_mass), sigma)[c];
        EXPECT_NEAR(at, k.minimum.hi, 1e-7 * (1.0 + std::abs(at))) << k.name;
        EXPECT_LE(k.minimum.hi, sampled[c] + tol) << schedule->description() << " " << k.name;
        EXPECT_EQ(k.pass, k.minimum.lo > 0.0);
        EXPECT_EQ(k.pass, k.failing_bands.empty()) << k.name;
      }
    }
  }
}

// Table 2: Δ3 = w m[(3 + 1.4m)(7.6 − 1.92m) + 1.2 w (5 − m)] (docs/stability.md §7) vanishes
// at m = 0 and is positive on (0, 1.5]: the continuum certificate fails exactly at 0.
TEST(ContinuumCertificateTest, Table2FailsOnlyAtZeroMass) {
  const PaperGainSchedule paper;
  const ContinuumCertificate full = CertifyContinuum(paper, {0.0, 1.5});
  EXPECT_FALSE(full.pass);
  EXPECT_EQ(full.pieces.size(), 1u);
  for (const ContinuumCondition& c : full.conditions) {
    const bool delta3 = c.name.find("a3*a2*a1") != std::string::npos;
    EXPECT_EQ(c.pass, !delta3) << c.name;
    if (!delta3) continue;
    // Δ3(0) = 0 exactly; in interval arithmetic its terms cancel only to rounding (0.6 is
    // an enclosure), so the minimum is bracketed around 0 and the band is "not proven > 0".
    EXPECT_LE(c.minimum.lo, 0.0);
    EXPECT_GE(c.minimum.hi, 0.0);
    EXPECT_LT(c.minimum.hi, 1e-11);
    EXPECT_EQ(c.argmin_mass, 0.0);
    ASSERT_EQ(c.failing_bands.size(), 1u);
    EXPECT_EQ(c.failing_bands[0].lo, 0.0);
    EXPECT_LE(c.failing_bands[0].hi, 1e-6);
  }
  const ContinuumCertificate light = CertifyContinuum(paper, {0.01, 1.5});
  EXPECT_TRUE(light.pass);
  for (const ContinuumCondition& c : light.conditions) {
    if (c.name != "x-beta: a3*a2*a1 - a1^2 - a3^2*a0") continue;
    // The closed form is increasing on [0.01, 1.5] here: its minimum is at 0.01.
    const double w = kG, m = 0.01;
    const double closed = w * m * ((3 + 1.4 * m) * (7.6 - 1.92 * m) + 1.2 * w * (5 - m));
    EXPECT_NEAR(c.argmin_mass, 0.01, 1e-9);
    EXPECT_TRUE(c.minimum.lo <= closed * (1 + 1e-12) && closed * (1 - 1e-12) <= c.minimum.hi)
        << c.minimum.ToString() << " vs " << closed;
  }
}

TEST(ContinuumCertificateTest, NarrowBandPassesTheGridAndFailsTheContinuum) {
  const KnotGainSchedule schedule = NarrowBandSchedule();
  // The grid check over the default range passes.
  EXPECT_TRUE(CertifyGainSchedule(schedule, ParseMassRange("0:1.5:0.05"), {}).pass);
  const ContinuumCertificate cert = CertifyContinuum(schedule, {0.0, 1.5});
  EXPECT_FALSE(cert.pass);
  int failing = 0;
  for (const ContinuumCondition& c : cert.conditions) {
    if (c.pass) continue;
    ++failing;
    EXPECT_NE(c.name.find("a3*a2*a1"), std::string::npos) << c.name;
    ASSERT_EQ(c.failing_bands.size(), 1u);
    const MassBand band = c.failing_bands[0];
    EXPECT_TRUE(band.proven);
    EXPECT_GT(band.lo, 0.70);
    EXPECT_LT(band.hi, 0.75);
    EXPECT_LT(band.hi - band.lo, 0.005);
    // Independently: A2 is unstable inside the band and stable just outside it.
    EXPECT_GT(Abscissa(schedule, 0.5 * (band.lo + band.hi)), 0.0);
    EXPECT_LT(Abscissa(schedule, band.lo - 1e-4), 0.0);
    EXPECT_LT(Abscissa(schedule, band.hi + 1e-4), 0.0);
    EXPECT_GT(c.argmin_mass, band.lo);
    EXPECT_LT(c.argmin_mass, band.hi);
  }
  EXPECT_EQ(failing, 2);  // Δ3 of x–β and y–α (the same gains on both axes)
}

TEST(ContinuumCertificateTest, MarginIsTheShift) {
  // At the certified margin of the designed schedule, a slightly larger σ fails.
  const auto designed = LoadGainSchedule(kSchedules + "designed.yaml");
  double worst = -INFINITY;
  for (int i = 0; i <= 3000; ++i) worst = std::max(worst, Abscissa(*designed, 1.5 * i / 3000));
  ASSERT_LT(worst, 0.0);
  EXPECT_TRUE(CertifyContinuum(*designed, {0.0, 1.5, 1.0, kG, -worst * 0.98}).pass);
  EXPECT_FALSE(CertifyContinuum(*designed, {0.0, 1.5, 1.0, kG, -worst * 1.02}).pass);
}

class OtherSchedule final : public GainSchedule {
 public:
  PositionGains Evaluate(double) const override { return Uniform(1, 1, 1, 1); }
  std::unique_ptr<GainSchedule> Clone() const override { return std::make_unique<OtherSchedule>(); }
  std::string description() const override { return "other"; }
};

TEST(ContinuumCertificateTest, BadOptionsAndUnknownTypesThrow) {
  const PaperGainSchedule paper;
  EXPECT_THROW(CertifyContinuum(paper, {1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(CertifyContinuum(paper, {-0.1, 0.5}), std::invalid_argument);
  EXPECT_THROW(CertifyContinuum(paper, {0.0, 1.5, 1.0, kG, -0.1}), std::invalid_argument);
  EXPECT_THROW(CertifyContinuum(paper, {0.0, 1.5, 1.0, kG, NAN}), std::invalid_argument);
  EXPECT_THROW(CertifyContinuum(OtherSchedule(), {0.0, 1.5}), std::invalid_argument);
  EXPECT_THROW(ParseMassInterval("1:0.5"), std::invalid_argument);
  EXPECT_THROW(ParseMassInterval("x:1"), std::invalid_argument);
  EXPECT_THROW(ParseMassInterval("0:1:2"), std::invalid_argument);
  EXPECT_EQ(ParseMassInterval("0.2:1.5"), (std::pair<double, double>{0.2, 1.5}));
}

}  // namespace
}  // namespace slung
