#include "config/smc_setup.h"

#include <cmath>
#include <stdexcept>

namespace slung {

SlidingModeDesign ResolveSmcDesign(const Scenario& s) {
  if (!s.smc.match_var_param) return s.smc.design;
  if (!s.gain_schedule) throw std::invalid_argument("ResolveSmcDesign: scenario has no schedule");
  return MatchVarParamAtHover(s.gain_schedule->Evaluate(s.smc.design_mass), s.vehicle.cable_length,
                              s.vehicle.gravity, s.smc.design.switching_gain);
}

ResolvedShaper ResolveSmcShaper(const Scenario& s) {
  ResolvedShaper r;
  const SmcSpec& spec = s.smc;
  const SlidingModeDesign design = ResolveSmcDesign(s);
  r.frequency = std::isnan(spec.shaper_frequency) ? design.swing_frequency : spec.shaper_frequency;
  r.damping = std::isnan(spec.shaper_damping) ? design.swing_damping : spec.shaper_damping;
  switch (spec.shaper) {
    case SmcSpec::Shaper::kNone:
      r.type = "none";
      r.impulses.amplitudes = {1.0};
      r.impulses.times = {0.0};
      break;
    case SmcSpec::Shaper::kZv:
      r.type = "zv";
      r.impulses = DesignZvShaper(r.frequency, r.damping);
      break;
    case SmcSpec::Shaper::kZvd:
      r.type = "zvd";
      r.impulses = DesignZvdShaper(r.frequency, r.damping);
      break;
    case SmcSpec::Shaper::kZvdd:
      r.type = "zvdd";
      r.impulses = DesignZvddShaper(r.frequency, r.damping);
      break;
  }
  r.sample_period = SuggestShaperSamplePeriod(r.impulses, spec.shaper_max_sample_period);
  return r;
}

SlidingModeGains ResolveSmcGains(const Scenario& s) {
  return DesignSlidingModeGains(ResolveSmcDesign(s), s.vehicle.cable_length, s.vehicle.gravity);
}

}  // namespace slung
