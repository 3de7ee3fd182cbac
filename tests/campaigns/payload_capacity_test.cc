// Payload capacity by bisection: the physical bound, bisection consistency (re-flown), more
// thrust never lowers the capacity, determinism, bad input.
#include "campaigns/payload_capacity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "reports/capacity_report.h"
#include "systems/controllers/paper_gain_schedule.h"

namespace slung {
namespace {

// A short point-to-point flight with thrust-limited rotors (1 m in each axis, 8 s).
Scenario ShortScenario(double max_thrust = 6.0) {
  Scenario s;
  s.name = "capacity-test";
  s.gain_schedule = std::make_shared<PaperGainSchedule>();
  s.rotors.enabled = true;
  s.rotors.configuration.max_thrust = max_thrust;
  s.trajectory.type = TrajectorySpec::Type::kSetPoint;
  s.trajectory.set_point = Eigen::Vector3d(1.0, 1.0, 1.0);
  s.duration = 8.0;
  return s;
}

CapacityOptions Fast(const std::vector<std::string>& controllers = {"var_param"}) {
  CapacityOptions o;
  o.controllers = controllers;
  o.tolerance = 0.02;
  o.check_points = 1;
  o.criteria.max_final_error = 0.15;
  o.jobs = 2;
  return o;
}

std::string Message(const Scenario& s, const CapacityOptions& o) {
  try {
    ResolveCapacityOptions(s, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// The capacity lies below the static hover bound 4 f_max/g − m_q; the flights at the capacity
// and at the next failing mass, flown again independently, complete and fail; the two are
// within the tolerance; the thrust-to-weight ratio is the formula's.
TEST(PayloadCapacityTest, BisectionIsConsistentAndBelowTheHoverBound) {
  const Scenario s = ShortScenario();
  const CapacityResult r = FindPayloadCapacity(s, Fast());
  const double bound = 4.0 * 6.0 / s.vehicle.gravity - s.vehicle.quadrotor_mass;
  EXPECT_NEAR(r.static_hover_bound, bound, 1e-12);
  EXPECT_NEAR(r.options.mass_max, bound, 1e-12);
  EXPECT_NEAR(r.empty_thrust_to_weight, 24.0 / (s.vehicle.quadrotor_mass * s.vehicle.gravity),
              1e-12);
  ASSERT_EQ(r.controllers.size(), 1u);
  const ControllerCapacity& c = r.controllers[0];
  ASSERT_TRUE(c.bracket_ok) << c.note;
  EXPECT_LE(c.capacity, bound);
  EXPECT_GT(c.first_failing_mass, c.capacity);
  EXPECT_LE(c.first_failing_mass - c.capacity, 0.02 + 1e-12);
  EXPECT_NEAR(c.thrust_to_weight,
              24.0 / ((s.vehicle.quadrotor_mass + c.capacity) * s.vehicle.gravity), 1e-12);
  EXPECT_GE(c.thrust_to_weight, 1.0);  // below the bound the rotors can hold the weight
  const CapacityFlight below =
      FlyCapacityFlight(s, ControllerType::kVarParam, c.capacity, Fast().criteria);
  const CapacityFlight above =
      FlyCapacityFlight(s, ControllerType::kVarParam, c.first_failing_mass, Fast().criteria);
  EXPECT_TRUE(below.completes) << below.reason;
  EXPECT_FALSE(above.completes);
  EXPECT_EQ(above.reason, c.above.reason);
  EXPECT_TRUE(std::isfinite(above.failure_time));
  // Every flight of the search is recorded, the failing ones with a reason.
  for (const CapacityFlight& f : c.flights) EXPECT_EQ(f.completes, f.reason.empty());
}

// A payload heavier than the hover bound cannot be held: it fails, whatever the controller.
TEST(PayloadCapacityTest, PayloadAboveTheHoverBoundFails) {
  const Scenario s = ShortScenario();
  const double bound = 24.0 / s.vehicle.gravity - s.vehicle.quadrotor_mass;
  for (const ControllerType controller : {ControllerType::kVarParam, ControllerType::kSmc}) {
    const CapacityFlight f = FlyCapacityFlight(s, controller, bound + 0.2, Fast().criteria);
    EXPECT_FALSE(f.completes) << ControllerTypeName(controller);
    EXPECT_GT(f.saturated_fraction, 0.0) << ControllerTypeName(controller);
  }
}

// The snatch-load limit: a flight whose peak tension is above the limit fails at the time of
// its peak, and the same flight completes with a limit above it.
TEST(PayloadCapacityTest, PeakTensionLimitFailsAtThePeak) {
  const Scenario s = ShortScenario();
  const double mass = 0.5;
  CapacityCriteria criteria = Fast().criteria;
  const CapacityFlight free = FlyCapacityFlight(s, ControllerType::kVarParam, mass, criteria);
  ASSERT_TRUE(free.completes) << free.reason;
  EXPECT_GT(free.peak_tension, 0.0);
  criteria.max_peak_tension = 1.01 * free.peak_tension;
  EXPECT_TRUE(FlyCapacityFlight(s, ControllerType::kVarParam, mass, criteria).completes);
  criteria.max_peak_tension = 0.5 * free.peak_tension;
  const CapacityFlight limited = FlyCapacityFlight(s, ControllerType::kVarParam, mass, criteria);
  EXPECT_FALSE(limited.completes);
  EXPECT_NE(limited.reason.find("peak tension"), std::string::npos) << limited.reason;
  EXPECT_GE(limited.failure_time, 0.0);
  EXPECT_LE(limited.failure_time, s.duration);
  CapacityOptions bad = Fast();
  bad.criteria.max_peak_tension = 0.0;
  EXPECT_NE(Message(s, bad).find("--max-snatch-load"), std::string::npos);
}

// Raising f_max never lowers the capacity (up to the bisection tolerance).
TEST(PayloadCapacityTest, MoreThrustDoesNotLowerTheCapacity) {
  const CapacityResult low = FindPayloadCapacity(ShortScenario(6.0), Fast());
  const CapacityResult high = FindPayloadCapacity(ShortScenario(7.0), Fast());
  ASSERT_TRUE(std::isfinite(low.controllers[0].capacity));
  ASSERT_TRUE(std::isfinite(high.controllers[0].capacity));
  EXPECT_GE(high.controllers[0].capacity, low.controllers[0].capacity - 0.02);
  EXPECT_GT(high.static_hover_bound, low.static_hover_bound);
}

// Both controllers searched in parallel give the same result as one at a time.
TEST(PayloadCapacityTest, ResultDoesNotDependOnThreads) {
  CapacityOptions o = Fast({"var_param", "smc"});
  o.tolerance = 0.05;
  o.check_points = 0;
  o.jobs = 1;
  const std::string serial = CapacityToJson(FindPayloadCapacity(ShortScenario(), o)).dump();
  o.jobs = 2;
  const CapacityResult parallel = FindPayloadCapacity(ShortScenario(), o);
  EXPECT_EQ(CapacityToJson(parallel).dump(), serial);
  EXPECT_EQ(parallel.controllers[1].controller, "smc");
  const std::string md = CapacityMarkdown(parallel, "x.yaml");
  EXPECT_NE(md.find("| smc | "), std::string::npos);
  EXPECT_NE(CapacityTable(parallel).find("static hover bound"), std::string::npos);
}

TEST(PayloadCapacityTest, BadInputNamesTheProblem) {
  Scenario none = ShortScenario();
  none.rotors.enabled = false;
  EXPECT_NE(Message(none, Fast()).find("rotors.max_thrust"), std::string::npos);
  CapacityOptions o = Fast();
  o.controllers = {"pid"};
  EXPECT_NE(Message(ShortScenario(), o).find("unknown controller 'pid'"), std::string::npos);
  o = Fast();
  o.mass_min = 1.0;
  o.mass_max = 0.5;
  EXPECT_NE(Message(ShortScenario(), o).find("--max"), std::string::npos);
  o = Fast();
  o.tolerance = 0.0;
  EXPECT_NE(Message(ShortScenario(), o).find("--tolerance"), std::string::npos);
  EXPECT_NE(Message(ShortScenario(2.0), Fast()).find("cannot lift the empty vehicle"),
            std::string::npos);
  Scenario changes = ShortScenario();
  changes.payload_changes.push_back({1.0, 0.2});
  EXPECT_NE(Message(changes, Fast()).find("payload.changes"), std::string::npos);
  EXPECT_THROW(FindPayloadCapacity(none, Fast()), std::invalid_argument);
}

}  // namespace
}  // namespace slung
