// Prints the numbers quoted in docs/stability.md (run:
// build/bin/design_table2_stability_report_test) and checks the qualitative findings against the
// closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stability/augmented_closed_loop.h"
#include "stability/closed_loop_matrix.h"
#include "stability/stability_certificate.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

TEST(Table2StabilityReport, CertificateOverZeroToOneAndAHalfKilograms) {
  const PaperGainSchedule paper;
  const StabilityCertificate cert =
      CertifyGainSchedule(paper, ParseMassRange("0:1.5:0.1"), CertificateOptions{});
  std::printf("%s\n", FormatCertificateText(cert).c_str());
  // Table 2 treats x and y alike, so the y–α block is the x–β block with the angle's sign
  // flipped (same eigenvalues); the z block is
  // λ² + 7λ + 6 = (λ + 1)(λ + 6) at every mass.
  std::printf("%8s  %s\n", "m_p", "eigenvalues of the x-beta (= y-alpha) block");
  for (const auto& c : cert.masses) {
    const Eigen::Matrix4d xb = XBetaBlock(c.gains, 1.0, 9.81);
    const Eigen::Vector4d flip(1.0, 1.0, -1.0, -1.0);
    EXPECT_EQ((flip.asDiagonal() * xb * flip.asDiagonal() - YAlphaBlock(c.gains, 1.0, 9.81))
                  .cwiseAbs()
                  .maxCoeff(),
              0.0);
    const Eigen::Vector4cd ev = xb.eigenvalues();
    std::printf("%8.2f ", c.payload_mass);
    for (int i = 0; i < 4; ++i) std::printf(" %8.4f%+.4fi", ev(i).real(), ev(i).imag());
    std::printf("\n");
  }
  // For small m_p the slowest mode is the lightly damped swing: its real part tends to zero
  // with m_p (K_pL, K_dL ∝ m_p), so the margin is smallest at the lightest payloads.
  EXPECT_GT(cert.masses[1].spectral_abscissa, cert.masses[5].spectral_abscissa);
  EXPECT_NEAR(std::abs(cert.masses[0].eigenvalues(0).imag()), std::sqrt(9.81), 1e-6);
}

TEST(Table2StabilityReport, EstimatorSign) {
  const PaperGainSchedule paper;
  const LinearModelParameters model;
  std::printf("%6s %-34s %-34s\n", "m_p", "printed (69): eigenvalues", "corrected: eigenvalues");
  for (double m : {0.5, 1.0}) {
    const PositionGains k = paper.Evaluate(m);
    const Eigen::Vector3cd p =
        VerticalEstimatorMatrix(k, m, model, EstimatorSign::kPrinted).eigenvalues();
    const Eigen::Vector3cd c =
        VerticalEstimatorMatrix(k, m, model, EstimatorSign::kCorrected).eigenvalues();
    std::printf("%6.2f", m);
    for (const auto* v : {&p, &c}) {
      std::printf("  ");
      for (int i = 0; i < 3; ++i) std::printf(" %.4f%+.4fi", (*v)(i).real(), (*v)(i).imag());
    }
    std::printf("\n");
    // The printed sign: λ1 λ2 λ3 = −a0 = k_m g k_pz / M > 0 with a3 > 0, so one real root > 0.
    EXPECT_GT(p.real().maxCoeff(), 0.0);
    EXPECT_LT(c.real().maxCoeff(), 0.0);
  }
}

TEST(Table2StabilityReport, FrozenMassEstimateError) {
  const PaperGainSchedule paper;
  const LinearModelParameters model;
  for (double mp : {0.5, 1.0}) {
    std::vector<double> estimates;
    for (int i = 0; i <= 8; ++i) estimates.push_back(0.25 * i);
    const auto sweep = MassErrorSweep(paper, mp, estimates, model);
    std::printf("true m_p = %.2f kg\n%8s %14s %14s %12s %12s\n", mp, "m_hat", "max Re(lam)",
                "shift", "a/L [1/s^2]", "e_z* [m]");
    for (const auto& p : sweep) {
      std::printf("%8.2f %14.5f %14.5f %12.4f %12.4f\n", p.estimate, p.spectral_abscissa,
                  p.abscissa_shift, p.swing_stiffness, p.vertical_offset);
      // A frozen estimate within [0, 2] kg never destabilises the linear loop; the z loop
      // only rescales by (m_q + m̂)/(m_q + m_p) > 0.
      EXPECT_LT(p.spectral_abscissa, 0.0) << mp << " " << p.estimate;
    }
  }
}

}  // namespace
}  // namespace slung
