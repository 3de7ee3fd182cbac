// capacity.json, capacity.md and the summary table, from a result made by hand.
#include "reports/capacity_report.h"

#include <gtest/gtest.h>

#include <string>

namespace slung {
namespace {

CapacityResult Example() {
  CapacityResult r;
  r.scenario = "heavy";
  r.max_rotor_thrust = 6.0;
  r.max_total_thrust = 24.0;
  r.quadrotor_mass = 1.5;
  r.gravity = 9.81;
  r.static_hover_bound = 24.0 / 9.81 - 1.5;
  r.empty_thrust_to_weight = 24.0 / (1.5 * 9.81);
  r.options.mass_max = 0.9;
  ControllerCapacity c;
  c.controller = "var_param";
  c.capacity = 0.71875;
  c.first_failing_mass = 0.734375;
  c.thrust_to_weight = 1.1;
  c.bracket_ok = true;
  c.above.payload_mass = 0.734375;
  c.above.reason = "slack cable";
  c.above.failure_time = 3.25;
  c.at_capacity.payload_mass = 0.71875;
  c.at_capacity.completes = true;
  c.flights = {c.at_capacity, c.above};
  r.controllers.push_back(c);
  ControllerCapacity none;  // even mass_min fails: capacity NaN
  none.controller = "smc";
  none.monotone = false;
  none.note = "the lightest mass of the bracket fails";
  r.controllers.push_back(none);
  return r;
}

TEST(CapacityReportTest, TableHasOneLinePerControllerAndTheBound) {
  EXPECT_EQ(CapacityTable(Example()),
            "controller  capacity [kg]        T/W     next fails  why the next mass failed\n"
            "var_param          0.7188      1.100         0.7344  slack cable at t = 3.25 s\n"
            "smc                   n/a        n/a            n/a  -\n"
            "  note: the lightest mass of the bracket fails\n"
            "static hover bound 4 f_max/g - m_q = 0.9465 kg; f_max = 6 N per rotor; "
            "empty-vehicle T/W = 1.631\n");
}

TEST(CapacityReportTest, JsonWritesNonFiniteNumbersAsNull) {
  const nlohmann::json j = CapacityToJson(Example());
  EXPECT_EQ(j["scenario"], "heavy");
  EXPECT_EQ(j["rotors"]["max_total_thrust"], 24.0);
  EXPECT_EQ(j["search"]["mass_max"], 0.9);
  ASSERT_EQ(j["controllers"].size(), 2u);
  EXPECT_EQ(j["controllers"][0]["capacity"], 0.71875);
  EXPECT_EQ(j["controllers"][0]["above"]["reason"], "slack cable");
  EXPECT_EQ(j["controllers"][0]["flights"].size(), 2u);
  EXPECT_TRUE(j["controllers"][0]["at_capacity"]["failure_time"].is_null());
  EXPECT_TRUE(j["controllers"][1]["capacity"].is_null());
  EXPECT_EQ(j["controllers"][1]["monotone"], false);
}

TEST(CapacityReportTest, MarkdownTablesPerControllerAndFlight) {
  const std::string md = CapacityMarkdown(Example(), "examples/heavy.yaml");
  EXPECT_EQ(md.rfind("# Payload capacity: `heavy`\n\nScenario `examples/heavy.yaml`.", 0), 0u);
  EXPECT_NE(md.find("| var_param | 0.7188 | 1.100 | 0.7344 | slack cable (t = 3.25 s) | "
                    "verified | yes |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| smc | n/a | n/a | n/a | - | NOT verified | **no** |\n"), std::string::npos);
  EXPECT_NE(md.find("- **smc**: the lightest mass of the bracket fails\n"), std::string::npos);
  EXPECT_NE(md.find("## var_param: every flight"), std::string::npos);
  EXPECT_NE(md.find("| 0.7344 | fails at t = 3.25 s: slack cable |"), std::string::npos);
}

}  // namespace
}  // namespace slung
