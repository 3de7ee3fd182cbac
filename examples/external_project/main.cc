// Composes a mass–spring–damper from slung's primitives and simulates it with CVODE.
#include <cmath>
#include <cstdio>

#include "systems/framework/diagram_builder.h"
#include "systems/framework/leaf_system.h"
#include "systems/primitives/gain.h"
#include "systems/primitives/vector_log_sink.h"
#include "systems/simulation/simulator.h"

namespace {

// m ẍ = u with state [x, v].
class Mass final : public slung::LeafSystem {
 public:
  Mass() : LeafSystem("mass") {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
    DeclareVectorInputPort("force", 1);
    DeclareVectorOutputPort("state", 2, &Mass::CalcState, slung::DirectFeedthrough::kNo);
  }

 private:
  void DoCalcTimeDerivatives(const slung::Context& c,
                             Eigen::Ref<Eigen::VectorXd> d) const override {
    d[0] = c.get_continuous_state()[1];
    d[1] = get_input_port(0).Eval(c)[0];
  }
  void CalcState(const slung::Context& c, Eigen::VectorXd* y) const {
    *y = c.get_continuous_state();
  }
};

}  // namespace

int main() {
  slung::DiagramBuilder builder;
  auto* mass = builder.AddSystem<Mass>();
  Eigen::MatrixXd k(1, 2);
  k << -4.0, -0.4;  // spring 4 N/m, damper 0.4 N·s/m
  auto* feedback = builder.AddSystem<slung::Gain>(k, "spring_damper");
  auto* log = builder.AddSystem<slung::VectorLogSink>(2, 0.5, std::vector<std::string>{"x", "v"});
  builder.Connect(mass->get_output_port(), feedback->get_input_port());
  builder.Connect(feedback->get_output_port(), mass->get_input_port());
  builder.Connect(mass->get_output_port(), log->get_input_port());
  auto diagram = builder.Build();
  slung::Simulator simulator(*diagram);
  simulator.AdvanceTo(5.0);
  const slung::TimeSeries& series = log->FindLog(simulator.get_context());
  for (int i = 0; i < series.size(); ++i) {
    std::printf("t=%.1f x=%+.6f\n", series.time(i), series.value(i, 0));
  }
  // Underdamped analytic solution: ζ = 0.1, ω_n = 2.
  const double wd = 2.0 * std::sqrt(1 - 0.01);
  const double exact = std::exp(-0.2 * 5.0) * (std::cos(wd * 5.0) + 0.2 / wd * std::sin(wd * 5.0));
  const double error = std::abs(series.value(series.size() - 1, 0) - exact);
  std::printf("error vs analytic at t=5: %.2e\n", error);
  return error < 1e-4 ? 0 : 1;
}
