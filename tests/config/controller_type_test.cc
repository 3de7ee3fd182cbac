#include "config/controller_type.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_error.h"
#include "config/scenario.h"

namespace slung {
namespace {

using ::testing::HasSubstr;

TEST(ControllerTypeTest, NamesRoundTrip) {
  EXPECT_THAT(ControllerTypeNames(),
              ::testing::ElementsAre("var_param", "smc", "disturbance_adaptive"));
  for (ControllerType t :
       {ControllerType::kVarParam, ControllerType::kSmc, ControllerType::kDisturbanceAdaptive}) {
    EXPECT_EQ(ParseControllerType(ControllerTypeName(t)), t);
  }
  EXPECT_FALSE(ParseControllerType("pid").has_value());
  EXPECT_FALSE(ParseControllerType("SMC").has_value());
}

TEST(ControllerTypeTest, ScenarioReadsAndWritesTheName) {
  const Scenario s = ParseScenario("controller: {type: smc}\n", "s.yaml");
  EXPECT_EQ(s.controller, ControllerType::kSmc);
  EXPECT_EQ(ScenarioToJson(s)["controller"]["type"], "smc");
  EXPECT_EQ(ParseScenario("", "s.yaml").controller, ControllerType::kVarParam);
  try {
    ParseScenario("controller: {type: smd}\n", "s.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr("expected one of var_param, smc, disturbance_adaptive, got 'smd'; did you "
                  "mean 'smc'?"));
  }
}

}  // namespace
}  // namespace slung
