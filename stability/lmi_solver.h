#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace slung {

/// A semidefinite program in the linear-matrix-inequality form
///   minimise cᵀy  subject to  Σ_i y_i F_i^(b) − F_0^(b) ⪰ 0  for every block b,
/// with symmetric F's (CSDP's dual form; SDPA's primal).
struct LmiProblem {
  std::vector<int> block_sizes;           ///< size of each block b
  Eigen::VectorXd cost;                   ///< c, one entry per variable y_i
  std::vector<Eigen::MatrixXd> constant;  ///< F_0^(b), per block
  /// coefficients[i][b] = F_i^(b) (a zero matrix when y_i does not enter block b).
  std::vector<std::vector<Eigen::MatrixXd>> coefficients;
};

/// What the solver returned.
struct LmiSolution {
  /// CSDP's return code: 0 solved, 1 primal infeasible (the LMI is unbounded below), 2 dual
  /// infeasible (the LMI has no solution), 3 solved to reduced accuracy, ≥ 4 failures.
  int status = -1;
  bool solved() const { return status == 0 || status == 3; }
  bool infeasible() const { return status == 2; }
  std::string message;  ///< a sentence describing `status`
  Eigen::VectorXd y;    ///< the variables (valid when solved())
  double objective = 0.0;
};

/// Solves the problem with CSDP (easy_sdp; its iteration log is suppressed). Throws
/// std::invalid_argument for inconsistent sizes or a non-symmetric matrix.
LmiSolution SolveLmi(const LmiProblem& problem);

}  // namespace slung
