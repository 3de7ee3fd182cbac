#pragma once

#include <string>

#include "config/scenario.h"
#include "systems/baseline/input_shaper.h"
#include "systems/baseline/sliding_mode_design.h"

namespace slung {

/// The reference shaper of a scenario's SMC baseline, with every derived value resolved.
struct ResolvedShaper {
  std::string type;            // "none", "zv", "zvd", "zvdd"
  double frequency = 0.0;      // ω of the mode it cancels, rad/s
  double damping = 0.0;        // ζ of that mode
  ShaperImpulses impulses;     // A_i, t_i (a single unit impulse at 0 for "none")
  double sample_period = 0.0;  // s, history sampling of InputShaper
};

/// The SMC design actually flown: MatchVarParamAtHover of the scenario's gain schedule at
/// smc.design_mass, or smc.design (tuning: manual). Throws std::invalid_argument as
/// MatchVarParamAtHover does.
SlidingModeDesign ResolveSmcDesign(const Scenario& scenario);

/// The shaper of `scenario.smc`: frequency and damping default to the SMC's closed-loop swing
/// mode (ω_s, ζ_s of ResolveSmcDesign; docs/baseline.md §4). Throws std::invalid_argument for
/// a mode the shaper designs reject.
ResolvedShaper ResolveSmcShaper(const Scenario& scenario);

/// The surface coefficients of ResolveSmcDesign for the scenario's vehicle.
SlidingModeGains ResolveSmcGains(const Scenario& scenario);

}  // namespace slung
