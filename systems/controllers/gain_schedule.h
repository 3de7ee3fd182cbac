#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace slung {

/// The gains of the parameter-adaptive position controller (eq. 67–69) at one payload mass.
/// Diagonals: K_pq, K_dq over (x, y, z); K_pL, K_dL over (α, β); k_m the estimator gain.
struct PositionGains {
  Eigen::Vector3d kpq = Eigen::Vector3d::Zero();
  Eigen::Vector3d kdq = Eigen::Vector3d::Zero();
  Eigen::Vector2d kpl = Eigen::Vector2d::Zero();
  Eigen::Vector2d kdl = Eigen::Vector2d::Zero();
  double km = 0.0;
};

/// Number of scalar gains in PositionGains (3 + 3 + 2 + 2 + 1).
inline constexpr int kNumPositionGains = 11;
using PositionGainVector = Eigen::Matrix<double, kNumPositionGains, 1>;

/// Packs the gains as [kpq, kdq, kpl, kdl, km] (interpolation and optimisation work on this).
inline PositionGainVector ToVector(const PositionGains& g) {
  PositionGainVector v;
  v << g.kpq, g.kdq, g.kpl, g.kdl, g.km;
  return v;
}

/// Inverse of ToVector.
inline PositionGains GainsFromVector(const PositionGainVector& v) {
  PositionGains g;
  g.kpq = v.segment<3>(0);
  g.kdq = v.segment<3>(3);
  g.kpl = v.segment<2>(6);
  g.kdl = v.segment<2>(8);
  g.km = v(10);
  return g;
}

/// Gains as a function of the (estimated) payload mass. Evaluate() is called from the
/// right-hand side: implementations must not allocate.
class GainSchedule {
 public:
  virtual ~GainSchedule() = default;
  virtual PositionGains Evaluate(double payload_mass) const = 0;
  virtual std::unique_ptr<GainSchedule> Clone() const = 0;
  /// A short human-readable description (e.g. "paper Table 2").
  virtual std::string description() const = 0;
};

}  // namespace slung
