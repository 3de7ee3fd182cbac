#pragma once

#include <Eigen/Dense>
#include <vector>

#include "systems/framework/context.h"
#include "systems/framework/system.h"

namespace slung {

/// Settings of Linearize.
struct LinearizationOptions {
  /// ε of the central-difference step h_i = ε·max(1, |x_i|) (likewise for inputs). With
  /// ε = 1e-6 the truncation error O(h²) and the round-off O(eps_mach·|f|/h) are both ≲ 1e-9
  /// for O(1) derivatives.
  double relative_step = 1e-6;
  /// The continuous states to perturb, as indices into the system's state vector; every other
  /// state is held at its value in the context (e.g. a frozen mass estimate). Empty: all.
  std::vector<int> state_indices;
  /// Also differentiate with respect to every input port of `system` (for a Diagram: its
  /// exported inputs), which must then have values in the context (FixValue).
  bool inputs = true;
  /// Also differentiate every output port of `system` (C and D).
  bool outputs = false;
};

/// A linear model δẋ = A δx + B δu, δy = C δx + D δu of a System about an operating point,
/// in the coordinates of `state_indices`.
struct LinearModel {
  Eigen::MatrixXd a;   ///< ∂f/∂x, n×n with n = state_indices.size()
  Eigen::MatrixXd b;   ///< ∂f/∂u, n×m over the input ports concatenated (m = 0 without inputs)
  Eigen::MatrixXd c;   ///< ∂y/∂x over the output ports concatenated (0 rows unless requested)
  Eigen::MatrixXd d;   ///< ∂y/∂u
  Eigen::VectorXd x0;  ///< the perturbed states at the operating point
  Eigen::VectorXd u0;  ///< the inputs at the operating point (concatenated)
  Eigen::VectorXd y0;  ///< the outputs at the operating point (when requested)
  Eigen::VectorXd xdot0;  ///< f(x0, u0) for the perturbed states: ≈ 0 at an equilibrium
  /// Indices into the system's continuous state of the rows/columns of A.
  std::vector<int> state_indices;
  /// Column of B where input port i starts (size num_input_ports() + 1; empty without inputs).
  std::vector<int> input_offsets;
  /// Row of C where output port i starts (size num_output_ports() + 1; empty without outputs).
  std::vector<int> output_offsets;
};

/// Linearises `system` about the time, state, inputs, discrete state and parameters in
/// `context` by central finite differences of System::CalcTimeDerivatives (and of the output
/// ports when requested): column j of A is (f(x + h_j e_j) − f(x − h_j e_j)) / (2 h_j). Works
/// on a copy of `context` (Context::SetFrom), so `context` is unchanged. Discrete state and
/// periodic events are held (a sampled block is treated as its current held value).
///
/// Throws std::invalid_argument for a context of another system, an out-of-range or
/// repeated state index or a non-positive step, and std::logic_error (from the framework)
/// when an input port has no value.
LinearModel Linearize(const System& system, const Context& context,
                      const LinearizationOptions& options = {});

/// The indices 0..size−1 without `held`: LinearizationOptions::state_indices that hold the
/// states `held` fixed.
std::vector<int> StateIndicesExcept(int size, const std::vector<int>& held);

/// A linear model on a manifold, in local coordinates z: the state moves on x = φ(z) (a unit
/// vector, a quaternion, ...), `basis` = ∂φ/∂z at the operating point (n×k, full column rank),
/// and
///   A_z = Φ⁺ A Φ,   B_z = Φ⁺ B,   C_z = C Φ,   Φ⁺ = (ΦᵀΦ)⁻¹Φᵀ.
/// This is exact when the manifold is invariant under the flow (A Φ lies in the range of Φ);
/// `invariance_residual`, if given, receives ‖A Φ − Φ A_z‖_F / max(1, ‖A Φ‖_F), which is
/// ≈ 0 then. A Φ only differentiates along the manifold, so how the model extends off it
/// (e.g. a non-unit quaternion) does not enter. x0 and state_indices are left as in `model`
/// (they describe the embedding); xdot0 becomes Φ⁺ xdot0.
LinearModel ExpressInCoordinates(const LinearModel& model, const Eigen::MatrixXd& basis,
                                 double* invariance_residual = nullptr);

}  // namespace slung
