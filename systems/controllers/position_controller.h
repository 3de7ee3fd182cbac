#pragma once

#include <memory>
#include <string>

#include "systems/controllers/position_control_law.h"
#include "systems/framework/leaf_system.h"

namespace slung {

/// A PositionControlLaw as a block. The law runs once per context change (a cache entry);
/// every output is a slice of that one evaluation.
///
/// Inputs: "state" (19, SlungLoadState), "reference" (9: p_d, ṗ_d, p̈_d), "mass_estimate"
/// (1, m̂, kg), and "disturbance_estimate" (3, δ̂, m/s²) for a law that uses one. Outputs, all direct
/// feedthrough: "thrust" (1, f, N), "desired_attitude" (9, R_d column-major), "u_q" (3, m/s², for
/// the mass estimator), "force" (3, F_d, N), and the law's own signal: "u_l" (2, rad/s²) or
/// "surface" (3, s, m/s).
class PositionController : public LeafSystem {
 public:
  /// The output that follows the four common ones.
  enum class LawSignal {
    kSwingCommand,  // "u_l" (parameter-adaptive law)
    kSurface,       // "surface" (sliding-mode law)
  };

  PositionController(std::unique_ptr<PositionControlLaw> law, LawSignal signal,
                     std::string name = "position_controller");

  const PositionControlLaw& law() const { return *law_; }

 private:
  // Layout of the cache entry holding one evaluation of the law.
  static constexpr int kThrust = 0;
  static constexpr int kAttitude = 1;
  static constexpr int kUq = 10;
  static constexpr int kForce = 13;
  static constexpr int kUl = 16;
  static constexpr int kSurface = 18;
  static constexpr int kLawOutputSize = 21;

  void CalcLawOutput(const Context& context, Eigen::VectorXd* packed) const;
  // Declares output `name` as entries [offset, offset + size) of the law's evaluation.
  void DeclareSliceOutput(std::string name, int offset, int size);

  std::unique_ptr<PositionControlLaw> law_;
  int state_port_ = -1;
  int reference_port_ = -1;
  int mass_port_ = -1;
  int disturbance_port_ = -1;
  const CacheEntry* law_output_ = nullptr;
};

}  // namespace slung
