#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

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
