#include "config/design_config.h"

#include <gtest/gtest.h>

#include <cmath>

#include "config/config_error.h"
#include "slung_source_paths.h"

namespace slung {
namespace {

const std::string kScenario =
    std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/paper-p2p-0.5kg.yaml";
const std::string kMinimal = "objective: {scenarios: [" + kScenario + "]}\n";

// The message of the ConfigError `yaml` raises ("" if none).
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseDesignConfig(yaml, "bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DesignConfigTest, ShippedDefaultLoadsWithItsDocumentedValues) {
  const DesignConfig c =
      LoadDesignConfig(std::string(SLUNG_SOURCE_DIR) + "/examples/designs/default.yaml");
  EXPECT_EQ(c.knots, (std::vector<double>{0.0, 0.4, 0.8, 1.2}));
  EXPECT_EQ(c.interpolation, KnotGainSchedule::Interpolation::kMonotoneCubic);
  EXPECT_EQ(c.scenarios.size(), 2u);
  EXPECT_EQ(c.report_scenarios.size(), 4u);
  EXPECT_TRUE(c.km.fixed);
  EXPECT_DOUBLE_EQ(c.km.initial, 1.0 / 3.0);
  EXPECT_EQ(c.margin, 0.1);
  EXPECT_EQ(c.max_thrust, 30.0);
  const std::vector<double> grid = c.StabilityMasses();
  ASSERT_EQ(grid.size(), 151u);
  EXPECT_EQ(grid.front(), 0.0);
  EXPECT_NEAR(grid.back(), 1.5, 1e-12);
}

TEST(DesignConfigTest, MinimalConfigTakesDefaults) {
  const DesignConfig c = ParseDesignConfig(kMinimal, "min.yaml");
  EXPECT_EQ(c.masses, (std::vector<double>{0.1, 0.4, 0.7, 1.0, 1.2}));
  EXPECT_EQ(c.start, "smooth");
  for (const GainRange& g : c.gains) {
    EXPECT_LT(g.min, g.max);
    EXPECT_GE(g.initial, g.min);
    EXPECT_LE(g.initial, g.max);
  }
  EXPECT_TRUE(c.report_scenarios.empty());
}

TEST(DesignConfigTest, StabilityGridIncludesAnUnalignedEnd) {
  DesignConfig c = ParseDesignConfig(
      kMinimal + "constraints: {stability_masses: {min: 0, max: 1.05, step: 0.1}}\n", "x");
  const std::vector<double> grid = c.StabilityMasses();
  ASSERT_EQ(grid.size(), 12u);
  EXPECT_EQ(grid.back(), 1.05);
}

TEST(DesignConfigTest, ErrorsNameFileKeyAndRange) {
  std::string e = ErrorOf(kMinimal + "constraint: {margin: 0.1}\n");
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'constraint'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'constraints'"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "constraints: {margin: -1}\n");
  EXPECT_NE(e.find("constraints.margin"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 100]"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {knots: [0, 0.5, 0.5]}\n");
  EXPECT_NE(e.find("parametrisation.knots"), std::string::npos) << e;
  EXPECT_NE(e.find("strictly increasing"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {gains: {kpl: {min: 2, max: 1}}}\n");
  EXPECT_NE(e.find("parametrisation.gains.kpl.max"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {gains: {kpl: {min: 0}}}\n");
  EXPECT_NE(e.find("parametrisation.gains.kpl.min"), std::string::npos) << e;
  EXPECT_NE(e.find("positive"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {gains: {kdl: {min: 1, max: 2, initial: 3}}}\n");
  EXPECT_NE(e.find("parametrisation.gains.kdl.initial"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {gains: {km: {fixed: 0.3, min: 0.1}}}\n");
  EXPECT_NE(e.find("parametrisation.gains.km.fixed"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {interpolation: cubic}\n");
  EXPECT_NE(e.find("monotone_cubic"), std::string::npos) << e;

  e = ErrorOf("objective: {masses: [0.5]}\n");
  EXPECT_NE(e.find("objective.scenarios"), std::string::npos) << e;

  e = ErrorOf("objective: {scenarios: [no-such-file.yaml]}\n");
  EXPECT_NE(e.find("objective.scenarios"), std::string::npos) << e;
  EXPECT_NE(e.find("no-such-file.yaml"), std::string::npos) << e;

  e = ErrorOf("objective: {scenarios: [" + kScenario + "], masses: [0.5, -1]}\n");
  EXPECT_NE(e.find("objective.masses"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "start: missing-schedule.yaml\n");
  EXPECT_NE(e.find("'start'"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "start: smooth\nsmooth_stage: {enabled: false}\n");
  EXPECT_NE(e.find("'start'"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "local_stage: {max_evaluations: 1.5}\n");
  EXPECT_NE(e.find("local_stage.max_evaluations"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "constraints: {stability_masses: {min: 1, max: 0.5}}\n");
  EXPECT_NE(e.find("constraints.stability_masses.max"), std::string::npos) << e;
}

// A name the file system refuses (a part longer than NAME_MAX) is bad input with the key named,
// not a filesystem_error escaping the reader (found by the design fuzzer).
TEST(DesignConfigTest, RefusesFileNamesTheSystemCannotLookUp) {
  std::string overlong;
  overlong.append(300, 'x');
  overlong.append(".yaml");
  std::string e = ErrorOf(kMinimal + "start: " + overlong + "\n");
  EXPECT_NE(e.find("'start'"), std::string::npos) << e;
  EXPECT_NE(e.find("too long"), std::string::npos) << e;

  e = ErrorOf("objective: {scenarios: [" + overlong + "]}\n");
  EXPECT_NE(e.find("objective.scenarios"), std::string::npos) << e;
}

TEST(DesignConfigTest, FurtherConstraintsAreOffByDefaultAndReadWithDerivedDefaults) {
  const DesignConfig off = ParseDesignConfig(kMinimal, "min.yaml");
  EXPECT_FALSE(off.rotor_limits || off.reference_enabled || off.continuum ||
               off.uncertainty_enabled || off.moving_enabled);
  const std::string table2 =
      std::string(SLUNG_SOURCE_DIR) + "/examples/schedules/paper-table2.yaml";
  const DesignConfig c = ParseDesignConfig(
      kMinimal + "constraints:\n  rotor_limits: true\n  reference: {schedule: " + table2 +
          ", compare: channel_total, tolerance: 0.05}\n  continuum: true\n"
          "  model_uncertainty: {cable_length: {min: 0.8}}\n  moving_estimate: {max_rate: 3}\n",
      "all.yaml");
  EXPECT_TRUE(c.rotor_limits && c.reference_enabled && c.continuum && c.uncertainty_enabled &&
              c.moving_enabled);
  ASSERT_NE(c.reference_schedule, nullptr);
  EXPECT_FALSE(c.reference_each_case);
  EXPECT_EQ(c.reference_tolerance, 0.05);
  EXPECT_EQ(c.uncertainty_cable_min, 0.8);
  // Absent: the scenario's cable length and attitude bandwidth.
  EXPECT_EQ(c.uncertainty_cable_max, c.scenarios.front().vehicle.cable_length);
  EXPECT_EQ(c.uncertainty_attitude_frequency, c.scenarios.front().attitude_natural_frequency);
  EXPECT_EQ(c.moving_rate, 3.0);
  const DesignConfig common =
      ParseDesignConfig(kMinimal + "constraints: {moving_estimate: {}}\n", "common.yaml");
  EXPECT_TRUE(common.moving_enabled);
  EXPECT_TRUE(std::isinf(common.moving_rate));
}

TEST(DesignConfigTest, BadFurtherConstraintKeysNameTheKeyAndRange) {
  std::string e = ErrorOf(kMinimal + "constraints: {reference: {tolerance: 0.1}}\n");
  EXPECT_NE(e.find("constraints.reference.schedule"), std::string::npos) << e;
  e = ErrorOf(kMinimal + "constraints: {reference: {schedule: no-such.yaml}}\n");
  EXPECT_NE(e.find("constraints.reference.schedule"), std::string::npos) << e;
  EXPECT_NE(e.find("no-such.yaml"), std::string::npos) << e;
  e = ErrorOf(kMinimal + "constraints: {reference: {schedule: " + std::string(SLUNG_SOURCE_DIR) +
              "/examples/schedules/paper-table2.yaml, tolerance: -0.1}}\n");
  EXPECT_NE(e.find("constraints.reference.tolerance"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 10]"), std::string::npos) << e;
  e = ErrorOf(kMinimal + "constraints: {reference: {schedule: " + std::string(SLUNG_SOURCE_DIR) +
              "/examples/schedules/paper-table2.yaml, compare: worst}}\n");
  EXPECT_NE(e.find("constraints.reference.compare"), std::string::npos) << e;
  EXPECT_NE(e.find("each_case"), std::string::npos) << e;
  e = ErrorOf(kMinimal +
              "constraints: {model_uncertainty: {cable_length: {min: 1.2, max: 0.9}}}\n");
  EXPECT_NE(e.find("constraints.model_uncertainty.cable_length.max"), std::string::npos) << e;
  EXPECT_NE(e.find("min = 1.2"), std::string::npos) << e;
  e = ErrorOf(kMinimal + "constraints: {model_uncertainty: {attitude_frequency: 5000}}\n");
  EXPECT_NE(e.find("constraints.model_uncertainty.attitude_frequency"), std::string::npos) << e;
  EXPECT_NE(e.find("3000"), std::string::npos) << e;
  e = ErrorOf(kMinimal + "constraints: {moving_estimate: {max_rate: 0}}\n");
  EXPECT_NE(e.find("constraints.moving_estimate.max_rate"), std::string::npos) << e;
  e = ErrorOf(kMinimal + "constraints: {moving_estimate: {rate: 1}}\n");
  EXPECT_NE(e.find("constraints.moving_estimate"), std::string::npos) << e;
  EXPECT_NE(e.find("max_rate"), std::string::npos) << e;  // the nearest valid key
  e = ErrorOf(kMinimal + "constraints: {rotor_limits: 6}\n");
  EXPECT_NE(e.find("constraints.rotor_limits"), std::string::npos) << e;
}

TEST(DesignConfigTest, DisturbanceDesignFliesItsControllerFromTheInitialGains) {
  const DesignConfig c = ParseDesignConfig(
      kMinimal + "parametrisation: {controller: disturbance_adaptive}\n", "min.yaml");
  EXPECT_EQ(c.controller, ControllerType::kDisturbanceAdaptive);
  const GainRange& rate = c.disturbance[static_cast<int>(DisturbanceGain::kRateXy)];
  EXPECT_FALSE(rate.fixed);
  EXPECT_EQ(rate.initial, 1.0);  // the scenario default c_x = c_y = 1
  EXPECT_TRUE(c.disturbance[static_cast<int>(DisturbanceGain::kRateZ)].fixed);
  EXPECT_TRUE(c.disturbance[static_cast<int>(DisturbanceGain::kLeakageXy)].fixed);
  // A var_param scenario is flown with the design's controller at its initial gains.
  ASSERT_EQ(c.scenarios.size(), 1u);
  EXPECT_EQ(c.scenarios[0].controller, ControllerType::kDisturbanceAdaptive);
  EXPECT_EQ(c.scenarios[0].disturbance_estimator.rate, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(c.scenarios[0].disturbance_estimator.leakage, Eigen::Vector3d(0, 0, 1));

  const DesignConfig d = ParseDesignConfig(
      kMinimal +
          "parametrisation:\n  controller: disturbance_adaptive\n  disturbance:\n"
          "    rate_xy: {min: 0.1, max: 3, initial: 0.5}\n    rate_z: {fixed: 0.4}\n"
          "    leakage_z: {fixed: 2}\n",
      "d.yaml");
  EXPECT_EQ(d.scenarios[0].disturbance_estimator.rate, Eigen::Vector3d(0.5, 0.5, 0.4));
  EXPECT_EQ(d.scenarios[0].disturbance_estimator.leakage, Eigen::Vector3d(0, 0, 2));

  const DesignConfig shipped =
      LoadDesignConfig(std::string(SLUNG_SOURCE_DIR) + "/examples/designs/disturbance.yaml");
  EXPECT_EQ(shipped.controller, ControllerType::kDisturbanceAdaptive);
  for (const Scenario& s : shipped.scenarios) {
    EXPECT_EQ(s.controller, ControllerType::kDisturbanceAdaptive) << s.name;
  }
  // The default design stays var_param and refuses another controller's scenario.
  const std::string wind =
      std::string(SLUNG_SOURCE_DIR) + "/examples/scenarios/steady-wind-disturbance-adaptive.yaml";
  const std::string e = ErrorOf("objective: {scenarios: [" + wind + "]}\n");
  EXPECT_NE(e.find("objective.scenarios"), std::string::npos) << e;
  EXPECT_NE(e.find("var_param"), std::string::npos) << e;
}

TEST(DesignConfigTest, BadDisturbanceGainsNameTheKeyAndRange) {
  const std::string head = kMinimal + "parametrisation:\n  controller: disturbance_adaptive\n";
  std::string e = ErrorOf(head + "  disturbance: {rate_xy: {min: -1}}\n");
  EXPECT_NE(e.find("parametrisation.disturbance.rate_xy.min"), std::string::npos) << e;
  EXPECT_NE(e.find("positive"), std::string::npos) << e;

  e = ErrorOf(head + "  disturbance: {leakage_xy: {fixed: -0.5}}\n");
  EXPECT_NE(e.find("parametrisation.disturbance.leakage_xy.fixed"), std::string::npos) << e;
  EXPECT_NE(e.find(">= 0"), std::string::npos) << e;

  e = ErrorOf(head + "  disturbance: {rate_z: {min: 0.1, max: 1}, leakage_z: {fixed: 0}}\n");
  EXPECT_NE(e.find("parametrisation.disturbance.rate_z"), std::string::npos) << e;
  EXPECT_NE(e.find("leakage_z"), std::string::npos) << e;

  e = ErrorOf(head + "  disturbance: {rate_x: {fixed: 1}}\n");
  EXPECT_NE(e.find("did you mean 'parametrisation.disturbance.rate_xy'"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {disturbance: {rate_xy: {fixed: 1}}}\n");
  EXPECT_NE(e.find("parametrisation.disturbance.rate_xy"), std::string::npos) << e;
  EXPECT_NE(e.find("controller: disturbance_adaptive"), std::string::npos) << e;

  e = ErrorOf(kMinimal + "parametrisation: {controller: smc}\n");
  EXPECT_NE(e.find("parametrisation.controller"), std::string::npos) << e;
  EXPECT_NE(e.find("disturbance_adaptive"), std::string::npos) << e;
}

}  // namespace
}  // namespace slung
