#include "systems/simulation/cvode_integrator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/simulation/serial_vector_kernels.h"
#include "systems/simulation/simulator.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

// The oscillator as a 3-block diagram: two integrators and a gain (ẍ = -ω² x).
std::unique_ptr<Diagram> HarmonicOscillator(double omega, double x0, double v0) {
  DiagramBuilder builder;
  auto* velocity = builder.AddSystem<test::IntegratorBlock>(1, v0, "velocity");
  auto* position = builder.AddSystem<test::IntegratorBlock>(1, x0, "position");
  auto* spring = builder.AddSystem<Gain>(-omega * omega, 1, "spring");
  builder.Connect(velocity->get_output_port(), position->get_input_port());
  builder.Connect(position->get_output_port(), spring->get_input_port());
  builder.Connect(spring->get_output_port(), velocity->get_input_port());
  builder.ExportOutput(position->get_output_port(), "x");
  return builder.Build("oscillator");
}

// Owns a SUNDIALS context and serial vectors of one length; `fast` carries the optimised
// kernels, `plain` SUNDIALS' own.
class SerialVectors {
 public:
  explicit SerialVectors(int n) : n_(n) {
    SUNContext_Create(nullptr, &context_);
    template_ = N_VNew_Serial(n, context_);
    N_VEnableFusedOps_Serial(template_, SUNTRUE);
    UseOptimizedSerialKernels(template_);
  }
  ~SerialVectors() {
    for (N_Vector v : owned_) N_VDestroy(v);
    N_VDestroy(template_);
    SUNContext_Free(&context_);
  }
  // A clone (inheriting the optimised kernels) filled with values of mixed sign and magnitude,
  // some exactly zero.
  N_Vector Random(std::mt19937* rng) {
    N_Vector v = N_VClone(template_);
    owned_.push_back(v);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int i = 0; i < n_; ++i) NV_Ith_S(v, i) = i % 7 == 3 ? 0.0 : std::ldexp(u(*rng), i % 9 - 4);
    return v;
  }
  N_Vector Copy(N_Vector v) {
    N_Vector c = N_VClone(template_);
    owned_.push_back(c);
    std::memcpy(NV_DATA_S(c), NV_DATA_S(v), sizeof(double) * n_);
    return c;
  }

 private:
  int n_;
  SUNContext context_ = nullptr;
  N_Vector template_ = nullptr;
  std::vector<N_Vector> owned_;
};

bool BitwiseEqual(N_Vector a, N_Vector b) {
  return std::memcmp(NV_DATA_S(a), NV_DATA_S(b), sizeof(double) * NV_LENGTH_S(a)) == 0;
}

// The optimised kernels give the bits SUNDIALS' own give, in every special case of the
// coefficients (±1, equal, opposite) and of aliasing (result in place of an operand).
TEST(SerialVectorKernelsTest, BitwiseEqualToSundialsKernels) {
  std::mt19937 rng(7);
  SerialVectors vectors(23);
  const double coefficients[] = {1.0, -1.0, 0.0, 0.37, -0.37, 2.5, 1.0 / 3.0};
  for (double a : coefficients) {
    for (double b : coefficients) {
      N_Vector x = vectors.Random(&rng), y = vectors.Random(&rng);
      N_Vector z1 = vectors.Random(&rng), z2 = vectors.Random(&rng);
      N_VLinearSum(a, x, b, y, z1);  // through the vector's (optimised) operations
      N_VLinearSum_Serial(a, x, b, y, z2);
      EXPECT_TRUE(BitwiseEqual(z1, z2)) << a << " " << b;
      N_Vector y1 = vectors.Copy(y), y2 = vectors.Copy(y);
      N_VLinearSum(a, x, b, y1, y1);
      N_VLinearSum_Serial(a, x, b, y2, y2);
      EXPECT_TRUE(BitwiseEqual(y1, y2)) << "in place of y: " << a << " " << b;
      N_Vector x1 = vectors.Copy(x), x2 = vectors.Copy(x);
      N_VLinearSum(a, x1, b, y, x1);
      N_VLinearSum_Serial(a, x2, b, y, x2);
      EXPECT_TRUE(BitwiseEqual(x1, x2)) << "in place of x: " << a << " " << b;
    }
    N_Vector x = vectors.Random(&rng), z1 = vectors.Random(&rng), z2 = vectors.Random(&rng);
    N_VScale(a, x, z1);
    N_VScale_Serial(a, x, z2);
    EXPECT_TRUE(BitwiseEqual(z1, z2));
    N_Vector x1 = vectors.Copy(x), x2 = vectors.Copy(x);
    N_VScale(a, x1, x1);
    N_VScale_Serial(a, x2, x2);
    EXPECT_TRUE(BitwiseEqual(x1, x2));
    N_VAddConst(x, a, z1);
    N_VAddConst_Serial(x, a, z2);
    EXPECT_TRUE(BitwiseEqual(z1, z2));
    N_VConst(a, z1);
    N_VConst_Serial(a, z2);
    EXPECT_TRUE(BitwiseEqual(z1, z2));
    N_VCompare(std::abs(a), x, z1);
    N_VCompare_Serial(std::abs(a), x, z2);
    EXPECT_TRUE(BitwiseEqual(z1, z2));
  }
  N_Vector x = vectors.Random(&rng), w = vectors.Random(&rng), y = vectors.Random(&rng);
  N_Vector z1 = vectors.Random(&rng), z2 = vectors.Random(&rng);
  EXPECT_EQ(N_VWrmsNorm(x, w), N_VWrmsNorm_Serial(x, w));
  EXPECT_EQ(N_VMaxNorm(x), N_VMaxNorm_Serial(x));
  EXPECT_EQ(N_VMin(x), N_VMin_Serial(x));
  N_VProd(x, y, z1);
  N_VProd_Serial(x, y, z2);
  EXPECT_TRUE(BitwiseEqual(z1, z2));
  N_VAbs(x, z1);
  N_VAbs_Serial(x, z2);
  EXPECT_TRUE(BitwiseEqual(z1, z2));
  N_VInv(w, z1);
  N_VInv_Serial(w, z2);
  EXPECT_TRUE(BitwiseEqual(z1, z2));
  // The fused operations, with and without the result in place of the first operand.
  for (int nvec = 1; nvec <= 5; ++nvec) {
    std::vector<double> c = {1.0, 0.25, -1.0, 3.0, -0.125};
    for (double c0 : {1.0, 0.7}) {
      c[0] = c0;
      std::vector<N_Vector> xs1, xs2, ys1, ys2, zs1, zs2;
      for (int i = 0; i < nvec; ++i) {
        xs1.push_back(vectors.Random(&rng));
        xs2.push_back(vectors.Copy(xs1.back()));
        ys1.push_back(vectors.Random(&rng));
        ys2.push_back(vectors.Copy(ys1.back()));
        zs1.push_back(vectors.Random(&rng));
        zs2.push_back(vectors.Random(&rng));
      }
      N_VLinearCombination(nvec, c.data(), xs1.data(), zs1[0]);
      N_VLinearCombination_Serial(nvec, c.data(), xs1.data(), zs2[0]);
      EXPECT_TRUE(BitwiseEqual(zs1[0], zs2[0])) << nvec;
      N_VLinearCombination(nvec, c.data(), xs1.data(), xs1[0]);
      N_VLinearCombination_Serial(nvec, c.data(), xs2.data(), xs2[0]);
      EXPECT_TRUE(BitwiseEqual(xs1[0], xs2[0])) << nvec;
      N_VScaleAddMulti(nvec, c.data(), x, ys1.data(), zs1.data());
      N_VScaleAddMulti_Serial(nvec, c.data(), x, ys1.data(), zs2.data());
      for (int i = 0; i < nvec; ++i) EXPECT_TRUE(BitwiseEqual(zs1[i], zs2[i])) << nvec;
      N_VScaleAddMulti(nvec, c.data(), x, ys1.data(), ys1.data());
      N_VScaleAddMulti_Serial(nvec, c.data(), x, ys2.data(), ys2.data());
      for (int i = 0; i < nvec; ++i) EXPECT_TRUE(BitwiseEqual(ys1[i], ys2[i])) << nvec;
    }
  }
}

class CvodeMethodTest : public ::testing::TestWithParam<SimulatorConfig::Integrator> {};

TEST_P(CvodeMethodTest, HarmonicOscillatorMatchesAnalyticSolution) {
  const double omega = 2.0, x0 = 0.7, v0 = -0.3;
  auto diagram = HarmonicOscillator(omega, x0, v0);
  SimulatorConfig config;
  config.integrator = GetParam();
  // BDF (orders <= 5) needs a tighter setting than Adams (<= 12) for the same accuracy.
  config.relative_tolerance = GetParam() == SimulatorConfig::Integrator::kCvodeBdf ? 1e-11 : 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  double worst = 0.0;
  for (double t = 0.5; t <= 10.0 + 1e-12; t += 0.5) {
    sim.AdvanceTo(t);
    const double x = diagram->get_output_port(0).Eval(sim.get_context())[0];
    const double exact = x0 * std::cos(omega * t) + v0 / omega * std::sin(omega * t);
    const double amplitude = std::hypot(x0, v0 / omega);
    worst = std::max(worst, std::abs(x - exact) / amplitude);
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(sim.statistics().steps, 0);
  EXPECT_GE(sim.statistics().rhs_evaluations, sim.statistics().steps);
}

TEST_P(CvodeMethodTest, DampedSpringMassMatchesAnalyticSolution) {
  const double m = 1.5, c = 0.4, k = 6.0, x0 = 1.0, v0 = 0.5;
  DiagramBuilder builder;
  auto* mass = builder.AddSystem<test::SpringMass>(m, 0.0, 0.0, x0, v0);
  Eigen::MatrixXd gains(1, 2);
  gains << -k, -c;  // spring and damper as a feedback gain
  auto* force = builder.AddSystem<Gain>(gains, "spring_damper");
  builder.Connect(mass->get_output_port(), force->get_input_port());
  builder.Connect(force->get_output_port(), mass->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.integrator = GetParam();
  config.relative_tolerance = GetParam() == SimulatorConfig::Integrator::kCvodeBdf ? 1e-11 : 1e-10;
  config.absolute_tolerance = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  for (double t = 1.0; t <= 8.0; t += 1.0) {
    sim.AdvanceTo(t);
    const double x = sim.get_context().get_continuous_state()[0];
    const double exact = test::DampedOscillatorPosition(m, c, k, x0, v0, t);
    EXPECT_NEAR(x, exact, 1e-8 * std::max(1e-3, std::abs(exact))) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AdamsAndBdf, CvodeMethodTest,
                         ::testing::Values(SimulatorConfig::Integrator::kCvodeAdams,
                                           SimulatorConfig::Integrator::kCvodeBdf));

// ẋ = x²: blows up at t = 1/x0.
class BlowUp final : public LeafSystem {
 public:
  BlowUp() : LeafSystem("blow_up") { DeclareContinuousState(Eigen::VectorXd::Constant(1, 1.0)); }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    d[0] = c.get_continuous_state()[0] * c.get_continuous_state()[0];
  }
};

TEST(CvodeIntegratorTest, FiniteTimeBlowUpThrowsWithTheTime) {
  BlowUp system;
  Simulator sim(system);
  try {
    sim.AdvanceTo(2.0);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_GT(e.time(), 0.9);
    EXPECT_LT(e.time(), 1.0 + 1e-6);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("simulation failed at t = "));
  }
}

// A right-hand side that throws: the exception comes back as a SimulationError with the time.
class ThrowsLate final : public LeafSystem {
 public:
  ThrowsLate() : LeafSystem("throws") { DeclareContinuousState(Eigen::VectorXd::Zero(1)); }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    if (c.get_time() > 0.25) throw std::runtime_error("cable went singular");
    d[0] = 1.0;
  }
};

TEST(CvodeIntegratorTest, ExceptionInRightHandSideCarriesTimeAndCause) {
  ThrowsLate system;
  Simulator sim(system);
  try {
    sim.AdvanceTo(1.0);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LE(e.time(), 1.0);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cable went singular"));
  }
}

TEST(CvodeIntegratorTest, TooMuchWorkIsReported) {
  auto diagram = HarmonicOscillator(200.0, 1.0, 0.0);
  SimulatorConfig config;
  config.max_steps = 50;
  config.relative_tolerance = 1e-12;
  config.absolute_tolerance = 1e-14;
  Simulator sim(*diagram, nullptr, config);
  try {
    sim.AdvanceTo(10.0);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CV_TOO_MUCH_WORK"));
    EXPECT_GT(e.time(), 0.0);
  }
}

}  // namespace
}  // namespace slung
