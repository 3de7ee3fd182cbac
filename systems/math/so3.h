#pragma once

#include <Eigen/Dense>

namespace slung {

/// SO(3) and unit-quaternion utilities used by the attitude controller (eq. 16–18).
///
/// Conventions: Hat(a) b = a × b; quaternions are stored (w, x, y, z) and map body to inertial
/// coordinates, like the plant state's attitude. All functions are allocation-free.

/// The skew-symmetric matrix â with â b = a × b (the paper's "wedge").
Eigen::Matrix3d Hat(const Eigen::Vector3d& a);

/// Inverse of Hat, applied to the skew-symmetric part of `m` (so a slightly non-skew input is
/// projected first rather than read from one triangle).
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);

/// exp(ŵ): rotation by |w| rad about w / |w| (Rodrigues' formula, eq. 17), with a series near 0.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);

/// The principal rotation logarithm log(R)^∨ = θ n with θ ∈ [0, π] (eq. 18). Computed through
/// the unit quaternion, so it is accurate near θ = 0 (no 0/0) and near θ = π (no division by
/// sin θ). At θ = π both signs of the axis are logarithms; which one is returned is decided
/// by rounding (callers such as the attitude controller must not rely on it).
/// `r` must be a rotation matrix (orthonormal, det +1) to rounding.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& r);

/// Rotation matrix of quaternion q = (w, x, y, z); q is normalised first (must be nonzero).
Eigen::Matrix3d QuaternionToRotation(const Eigen::Vector4d& q);

/// Unit quaternion (w, x, y, z) of rotation matrix `r`, with w ≥ 0 (Shepperd's method: the
/// largest of the four candidate pivots is used, so it is accurate for every angle).
Eigen::Vector4d RotationToQuaternion(const Eigen::Matrix3d& r);

/// Hamilton product a ⊗ b of quaternions (w, x, y, z).
Eigen::Vector4d QuaternionProduct(const Eigen::Vector4d& a, const Eigen::Vector4d& b);

/// Unit quaternion of the rotation exp(ŵ).
Eigen::Vector4d QuaternionExp(const Eigen::Vector3d& w);

/// Rotation angle θ ∈ [0, π] between the identity and `r`, i.e. |LogSO3(r)|.
double RotationAngle(const Eigen::Matrix3d& r);

}  // namespace slung
