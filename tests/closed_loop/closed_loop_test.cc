// The closed loop assembled from a scenario: hover is an equilibrium, and the SMC's input shaper
// designed on the closed-loop swing mode removes that mode.
#include "closed_loop/closed_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "closed_loop/flight_log_selection.h"
#include "closed_loop/flight_warnings.h"
#include "closed_loop/metric_log_channels.h"
#include "closed_loop/scenario_runner.h"
#include "config/smc_setup.h"
#include "systems/controllers/paper_gain_schedule.h"
#include "systems/simulation/simulator.h"

namespace slung {
namespace {

// Hovering at the set point with the payload hanging still and m̂ = m_p, the assembled closed
// loop (shaper, position controller, mass estimator, attitude controller, drag) stays put, for
// either position controller.
TEST(BuildClosedLoopTest, HoverIsAnEquilibriumOfTheClosedLoop) {
  for (const auto& [controller, mass] :
       {std::pair{ControllerType::kSmc, 0.5}, std::pair{ControllerType::kSmc, 1.0},
        std::pair{ControllerType::kVarParam, 0.5}, std::pair{ControllerType::kVarParam, 1.0}}) {
    SCOPED_TRACE(controller == ControllerType::kSmc ? "smc" : "var_param");
    Scenario s;
    s.controller = controller;
    s.gain_schedule = std::make_shared<PaperGainSchedule>();
    s.vehicle.payload_mass = mass;
    s.initial_position = Eigen::Vector3d(0.3, -0.2, 1.0);
    s.trajectory.set_point = s.initial_position;
    s.initial_mass_estimate = mass;
    s.duration = 10.0;
    ClosedLoop loop = BuildClosedLoop(s, /*log=*/true);
    Simulator sim(*loop.diagram, nullptr, s.integrator);
    sim.AdvanceTo(s.duration);
    const TimeSeries& log = loop.logger->FindLog(sim.get_context());
    double worst_position = 0.0, worst_swing = 0.0, worst_thrust = 0.0;
    const double weight = (s.vehicle.quadrotor_mass + mass) * s.vehicle.gravity;
    for (int k = 0; k < log.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        worst_position =
            std::max(worst_position, std::abs(log.value(k, i) - s.initial_position[i]));
      }
      worst_swing = std::max({worst_swing, std::abs(log.value(k, log.ColumnIndex("alpha"))),
                              std::abs(log.value(k, log.ColumnIndex("beta")))});
      worst_thrust =
          std::max(worst_thrust, std::abs(log.value(k, log.ColumnIndex("thrust")) - weight));
    }
    EXPECT_LT(worst_position, 1e-9) << mass;
    EXPECT_LT(worst_swing, 1e-9) << mass;
    EXPECT_LT(worst_thrust, 1e-9 * weight) << mass;
    EXPECT_NEAR(log.value(log.size() - 1, log.ColumnIndex("m_hat")), mass, 1e-9);
  }
}

// With the SMC, the ZVD shaper designed on its closed-loop swing mode (ω_s, ζ_s of the design)
// removes that mode from the response to a small step (in the layer, so the loop is linear): after
// the last impulse the swing no longer oscillates (only the real poles' tail is left), whereas the
// unshaped step leaves it ringing.
TEST(BuildClosedLoopTest, SmcShaperOnTheClosedLoopSwingModeRemovesTheRingingAfterAStep) {
  struct Response {
    double residual = 0.0;  // max |β| after the ZVD's last impulse
    int sign_changes = 0;
  };
  auto scenario = [](SmcSpec::Shaper shaper) {
    Scenario s;
    s.controller = ControllerType::kSmc;
    s.gain_schedule = std::make_shared<PaperGainSchedule>();
    s.vehicle.payload_mass = 0.75;
    s.initial_mass_estimate = 0.75;
    s.drag_enabled = false;
    s.trajectory.set_point = Eigen::Vector3d(0.05, 0.0, 0.0);
    s.duration = 10.0;
    s.log_period = 0.005;
    s.smc.shaper = shaper;
    return s;
  };
  const ResolvedShaper zvd = ResolveSmcShaper(scenario(SmcSpec::Shaper::kZvd));
  const SlidingModeDesign design = ResolveSmcDesign(scenario(SmcSpec::Shaper::kZvd));
  EXPECT_DOUBLE_EQ(zvd.frequency, design.swing_frequency);
  EXPECT_DOUBLE_EQ(zvd.damping, design.swing_damping);
  const double window = zvd.impulses.times.back();
  auto fly = [&](SmcSpec::Shaper shaper) {
    const Scenario s = scenario(shaper);
    ClosedLoop loop = BuildClosedLoop(s, true);
    Simulator sim(*loop.diagram, nullptr, s.integrator);
    sim.AdvanceTo(s.duration);
    const TimeSeries& log = loop.logger->FindLog(sim.get_context());
    const int beta = log.ColumnIndex("beta");
    Response r;
    double previous = 0.0;
    for (int k = 0; k < log.size(); ++k) {
      if (log.time(k) < window) continue;
      const double b = log.value(k, beta);
      r.residual = std::max(r.residual, std::abs(b));
      if (previous != 0.0 && b * previous < 0.0) ++r.sign_changes;
      previous = b;
    }
    return r;
  };
  const Response shaped = fly(SmcSpec::Shaper::kZvd);
  const Response unshaped = fly(SmcSpec::Shaper::kNone);
  EXPECT_GT(window, 1.0);
  EXPECT_EQ(shaped.sign_changes, 0);
  EXPECT_GE(unshaped.sign_changes, 2);
  EXPECT_LT(shaped.residual, 0.4 * unshaped.residual);
}

// A 3-s set-point flight with a mass estimate far from the payload's, so that every channel moves.
Scenario ShortSetPointFlight() {
  Scenario s;
  s.gain_schedule = std::make_shared<PaperGainSchedule>();
  s.vehicle.payload_mass = 0.7;
  s.initial_mass_estimate = 0.2;
  s.trajectory.set_point = Eigen::Vector3d(0.5, -0.5, 0.5);
  s.duration = 3.0;
  return s;
}

// A flight with the metrics-only log takes the same steps as with the full log and its log
// holds the full log's columns of the same names, bit for bit, so its metrics are the same.
TEST(BuildClosedLoopTest, MetricsLogHoldsTheFullLogsColumnsAndTheSameSteps) {
  Scenario s = ShortSetPointFlight();
  const FlightResult full = RunScenario(s, FlightLog::kFull);
  const FlightResult lean = RunScenario(s, FlightLog::kMetrics);
  EXPECT_EQ(lean.statistics.steps, full.statistics.steps);
  EXPECT_EQ(lean.statistics.rhs_evaluations, full.statistics.rhs_evaluations);
  EXPECT_EQ(lean.cable.at("peak_tension"), full.cable.at("peak_tension"));
  ASSERT_EQ(lean.log.size(), full.log.size());
  EXPECT_EQ(lean.log.labels(), MetricLogChannels::ChannelLabels());
  EXPECT_EQ(lean.log.times(), full.log.times());
  for (const std::string& label : lean.log.labels()) {
    SCOPED_TRACE(label);
    EXPECT_EQ(lean.log.Column(label), full.log.Column(label));
  }
  EXPECT_THROW(RunScenario(s, FlightLog::kNone), std::invalid_argument);
}

// A streamed flight hands on, in pieces, exactly the full log of the same flight kept whole (a
// payload change in the middle included), and the pieces' summary columns give the same
// summary and warnings.
TEST(BuildClosedLoopTest, StreamedFlightHandsOnTheFullLogInPieces) {
  Scenario s = ShortSetPointFlight();
  s.payload_changes.push_back({1.234, 0.4, false});
  const FlightResult whole = RunScenario(s);
  std::vector<int> sizes;
  TimeSeries joined(whole.log.width(), whole.log.labels());
  FlightLogSelection selection(s.duration, s.log_period);
  FlightResult streamed = RunScenarioStreamed(
      s,
      [&](TimeSeries piece) {
        sizes.push_back(piece.size());
        EXPECT_EQ(piece.labels(), whole.log.labels());
        for (int k = 0; k < piece.size(); ++k) joined.Append(piece.time(k), piece.row(k));
        selection.Add(piece);
      },
      /*piece_samples=*/64);
  EXPECT_TRUE(streamed.log.empty());
  EXPECT_EQ(streamed.statistics.steps, whole.statistics.steps);
  EXPECT_EQ(streamed.cable, whole.cable);
  ASSERT_EQ(joined.size(), whole.log.size());
  EXPECT_EQ(joined.times(), whole.log.times());
  EXPECT_EQ(joined.values(), whole.log.values());
  ASSERT_GE(sizes.size(), 4u);
  for (size_t i = 0; i + 1 < sizes.size(); ++i) EXPECT_EQ(sizes[i], 64);
  EXPECT_GE(sizes.back(), 1);
  EXPECT_LE(sizes.back(), 64);

  streamed.log = selection.Take();
  EXPECT_EQ(streamed.log.labels(), FlightLogSelection::Labels());
  for (const std::string& label : streamed.log.labels()) {
    SCOPED_TRACE(label);
    EXPECT_EQ(streamed.log.Column(label), whole.log.Column(label));
  }
  nlohmann::json a = MakeSummary(s, whole), b = MakeSummary(s, streamed);
  a.erase("wall_time");
  b.erase("wall_time");
  EXPECT_EQ(a, b);
  EXPECT_EQ(FlightWarnings(streamed.log), FlightWarnings(whole.log));
  EXPECT_THROW(RunScenarioStreamed(
                   s, [](TimeSeries) {}, 0),
               std::invalid_argument);
  EXPECT_THROW(FlightLogSelection(1.0, 0.0), std::invalid_argument);
  FlightLogSelection lean(1.0, 0.1);
  EXPECT_THROW(lean.Add(TimeSeries(1, {"x"})), std::invalid_argument);
}

}  // namespace
}  // namespace slung
