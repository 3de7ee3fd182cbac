// Framework overhead: the harmonic oscillator as a 3-block diagram (two integrators and a
// gain) against the same equations as one hand-written right-hand side, with the same
// integrator and the same steps (RK4, h = 1 ms, 10 s), and with CVODE.
#include <benchmark/benchmark.h>

#include "systems/framework/diagram_builder.h"
#include "systems/primitives/gain.h"
#include "systems/simulation/simulator.h"
#include "tests/common/test_systems.h"

namespace slung {
namespace {

constexpr double kOmega2 = 4.0;
constexpr double kHorizon = 10.0;
constexpr double kStep = 1e-3;

std::unique_ptr<Diagram> ThreeBlockOscillator() {
  DiagramBuilder builder;
  auto* velocity = builder.AddSystem<test::IntegratorBlock>(1, 0.0, "velocity");
  auto* position = builder.AddSystem<test::IntegratorBlock>(1, 1.0, "position");
  auto* spring = builder.AddSystem<Gain>(-kOmega2, 1, "spring");
  builder.Connect(velocity->get_output_port(), position->get_input_port());
  builder.Connect(position->get_output_port(), spring->get_input_port());
  builder.Connect(spring->get_output_port(), velocity->get_input_port());
  return builder.Build();
}

// Same equations written as one leaf (state [x, v]).
class OscillatorLeaf final : public LeafSystem {
 public:
  OscillatorLeaf() : LeafSystem("oscillator") { DeclareContinuousState(Eigen::Vector2d(0.0, 1.0)); }

 private:
  void DoCalcTimeDerivatives(const Context& c, Eigen::Ref<Eigen::VectorXd> d) const override {
    const auto x = c.get_continuous_state();
    d[0] = -kOmega2 * x[1];
    d[1] = x[0];
  }
};

void RunRk4(const System& system, benchmark::State& state) {
  SimulatorConfig config;
  config.integrator = SimulatorConfig::Integrator::kRungeKutta4;
  config.rk4_step_size = kStep;
  int64_t rhs = 0;
  for (auto _ : state) {
    Simulator sim(system, nullptr, config);
    sim.AdvanceTo(kHorizon);
    rhs = sim.statistics().rhs_evaluations;
    benchmark::DoNotOptimize(sim.get_context().get_continuous_state()[0]);
  }
  state.counters["rhs_evals"] = static_cast<double>(rhs);
}

void BM_Rk4Diagram3Blocks(benchmark::State& state) { RunRk4(*ThreeBlockOscillator(), state); }
void BM_Rk4SingleLeaf(benchmark::State& state) { RunRk4(OscillatorLeaf(), state); }

// Hand-written: the RHS as a plain function in a plain RK4 loop, no framework at all.
void BM_Rk4HandWritten(benchmark::State& state) {
  auto f = [](const Eigen::Vector2d& x) { return Eigen::Vector2d(-kOmega2 * x[1], x[0]); };
  for (auto _ : state) {
    Eigen::Vector2d x(0.0, 1.0);
    const int n = static_cast<int>(kHorizon / kStep + 0.5);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d k1 = f(x);
      const Eigen::Vector2d k2 = f(x + 0.5 * kStep * k1);
      const Eigen::Vector2d k3 = f(x + 0.5 * kStep * k2);
      const Eigen::Vector2d k4 = f(x + kStep * k3);
      x += (kStep / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    benchmark::DoNotOptimize(x[0]);
  }
  state.counters["rhs_evals"] = 4.0 * kHorizon / kStep;
}

void RunCvode(const System& system, benchmark::State& state) {
  int64_t steps = 0;
  for (auto _ : state) {
    Simulator sim(system);
    sim.AdvanceTo(kHorizon);
    steps = sim.statistics().steps;
    benchmark::DoNotOptimize(sim.get_context().get_continuous_state()[0]);
  }
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_CvodeDiagram3Blocks(benchmark::State& state) { RunCvode(*ThreeBlockOscillator(), state); }
void BM_CvodeSingleLeaf(benchmark::State& state) { RunCvode(OscillatorLeaf(), state); }

BENCHMARK(BM_Rk4Diagram3Blocks)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Rk4SingleLeaf)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Rk4HandWritten)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvodeDiagram3Blocks)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvodeSingleLeaf)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace slung
