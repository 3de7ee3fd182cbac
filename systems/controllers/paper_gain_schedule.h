#pragma once

#include <memory>
#include <string>

#include "systems/controllers/gain_schedule.h"

namespace slung {

/// The paper's mass-dependent gains (Table 2), affine in the payload mass m:
///   K_pq = diag(1, 1, 6),  K_dq = diag(0.6(5 − m), 0.6(5 − m), 7),
///   K_pL = diag(16m/5, 16m/5),  K_dL = diag(2m, 2m),  k_m = 1/3.
/// The formula is evaluated as printed for any m; K_dq stays positive only for m < 5 kg, and at
/// m = 0 the swing gains vanish (callers clamp the estimate to m ≥ 0).
class PaperGainSchedule final : public GainSchedule {
 public:
  PositionGains Evaluate(double payload_mass) const override;
  std::unique_ptr<GainSchedule> Clone() const override;
  std::string description() const override { return "paper Table 2"; }
};

}  // namespace slung
