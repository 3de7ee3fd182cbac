#pragma once

#include <Eigen/Dense>
#include <limits>

namespace slung {

/// Physical parameters of the quadrotor with a cable-suspended payload (paper Sec. II, IV), SI.
///
/// Defaults are the paper's vehicle: m_q = 1.008 kg, L = 1 m, J = diag(11.9, 11.9, 20.8) g·m²,
/// with the lighter of its two payloads (0.5 kg).
struct SlungLoadParameters {
  double quadrotor_mass = 1.008;  ///< m_q, kg
  double payload_mass = 0.5;      ///< m_p, kg
  double cable_length = 1.0;      ///< L, m
  double gravity = 9.81;          ///< g, m/s²
  /// Principal moments of inertia of the quadrotor about its body axes, kg·m².
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d(11.9e-3, 11.9e-3, 20.8e-3);
  /// e, restitution of the cable's snatch when a slack cable tightens: 0 perfectly inelastic
  /// (the payload's radial relative speed is taken out), 1 elastic. In [0, 1].
  double cable_restitution = 0.0;
  /// Height of the ground plane the payload can rest on, m; −inf (the default): no ground.
  double ground_height = -std::numeric_limits<double>::infinity();

  /// Throws std::invalid_argument naming the first field that is not positive and finite
  /// (cable_restitution: not in [0, 1]; ground_height: NaN or +inf).
  void Validate() const;
};

}  // namespace slung
