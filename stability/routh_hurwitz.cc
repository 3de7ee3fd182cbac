#include "stability/routh_hurwitz.h"

#include <cmath>
#include <utility>

namespace slung {
namespace {

StabilityCondition MakeCondition(std::string_view block, std::string_view name,
                                 std::string expression, double value, double scale = 0.0) {
  StabilityCondition c;
  c.name.reserve(block.size() + 2 + name.size());
  c.name.append(block).append(": ").append(name);
  c.expression = std::move(expression);
  c.value = value;
  c.scale = scale;
  c.pass = value > kConditionTolerance * scale;
  return c;
}

// Replaces the generic expression of each condition with its closed form in the gains of one
// swing block, so a report reads in the names a designer tunes.
void DescribeSwingBlock(std::vector<StabilityCondition>* conditions, std::string_view kp,
                        std::string_view kd, std::string_view kpl, std::string_view kdl) {
  const std::string p(kp), d(kd), pl(kpl), dl(kdl);
  const std::string expressions[6] = {
      d + " + " + dl,
      p + " + " + pl + " + g/L",
      "(g/L) " + d,
      "(g/L) " + p,
      "(" + d + " + " + dl + ")(" + p + " + " + pl + ") + (g/L) " + dl,
      "(g/L) [(" + d + " + " + dl + ")(" + d + " " + pl + " - " + dl + " " + p + ") + (g/L) " + d +
          " " + dl + "]",
  };
  for (int i = 0; i < 6; ++i) (*conditions)[i].expression = expressions[i];
}

}  // namespace

std::vector<StabilityCondition> QuarticHurwitzConditions(const QuarticCoefficients& c,
                                                         std::string_view block) {
  std::vector<StabilityCondition> out;
  out.reserve(6);
  out.push_back(MakeCondition(block, "a3", "a3", c.a3));
  out.push_back(MakeCondition(block, "a2", "a2", c.a2));
  out.push_back(MakeCondition(block, "a1", "a1", c.a1));
  out.push_back(MakeCondition(block, "a0", "a0", c.a0));
  out.push_back(MakeCondition(block, "a3*a2 - a1", "a3*a2 - a1", c.a3 * c.a2 - c.a1,
                              std::abs(c.a3 * c.a2) + std::abs(c.a1)));
  out.push_back(
      MakeCondition(block, "a3*a2*a1 - a1^2 - a3^2*a0", "a3*a2*a1 - a1^2 - a3^2*a0",
                    c.a3 * c.a2 * c.a1 - c.a1 * c.a1 - c.a3 * c.a3 * c.a0,
                    std::abs(c.a3 * c.a2 * c.a1) + c.a1 * c.a1 + std::abs(c.a3 * c.a3 * c.a0)));
  return out;
}

std::vector<StabilityCondition> CubicHurwitzConditions(const CubicCoefficients& c,
                                                       std::string_view block) {
  std::vector<StabilityCondition> out;
  out.reserve(4);
  out.push_back(MakeCondition(block, "a2", "a2", c.a2));
  out.push_back(MakeCondition(block, "a1", "a1", c.a1));
  out.push_back(MakeCondition(block, "a0", "a0", c.a0));
  out.push_back(MakeCondition(block, "a2*a1 - a0", "a2*a1 - a0", c.a2 * c.a1 - c.a0,
                              std::abs(c.a2 * c.a1) + std::abs(c.a0)));
  return out;
}

std::vector<StabilityCondition> QuadraticHurwitzConditions(const QuadraticCoefficients& c,
                                                           std::string_view block) {
  std::vector<StabilityCondition> out;
  out.reserve(2);
  out.push_back(MakeCondition(block, "a1", "a1", c.a1));
  out.push_back(MakeCondition(block, "a0", "a0", c.a0));
  return out;
}

std::vector<StabilityCondition> RouthHurwitzConditions(const PositionGains& gains,
                                                       double cable_length, double gravity) {
  std::vector<StabilityCondition> out;
  out.reserve(14);
  std::vector<StabilityCondition> xb = QuarticHurwitzConditions(
      XBetaCharacteristicPolynomial(gains, cable_length, gravity), "x-beta");
  DescribeSwingBlock(&xb, "kpq_x", "kdq_x", "kpL_beta", "kdL_beta");
  std::vector<StabilityCondition> ya = QuarticHurwitzConditions(
      YAlphaCharacteristicPolynomial(gains, cable_length, gravity), "y-alpha");
  DescribeSwingBlock(&ya, "kpq_y", "kdq_y", "kpL_alpha", "kdL_alpha");
  std::vector<StabilityCondition> z =
      QuadraticHurwitzConditions(VerticalCharacteristicPolynomial(gains), "z");
  z[0].expression = "kdq_z";
  z[1].expression = "kpq_z";
  for (auto* part : {&xb, &ya, &z}) {
    for (auto& c : *part) out.push_back(std::move(c));
  }
  return out;
}

bool AllConditionsPass(const std::vector<StabilityCondition>& conditions) {
  if (conditions.empty()) return false;
  for (const auto& c : conditions) {
    if (!c.pass) return false;
  }
  return true;
}

}  // namespace slung
