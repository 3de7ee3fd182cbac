#pragma once

#include "design/gain_schedule_design.h"

namespace slung {

// In its own file so that a program flying and evaluating schedules (the reports, `slung
// simulate`) does not link, load and initialise Ipopt and NLopt.

/// Runs the design: start point (config.start), the Ipopt smooth stage (if start is
/// "smooth"), the optional NLopt ISRES global stage, then NLopt COBYLA on the simulated
/// objective. Every simulation-based evaluation is checked; the result is the best FEASIBLE
/// point seen (never an infeasible one when a feasible point was evaluated). Deterministic:
/// the same config gives the same schedule bytes whatever `options.jobs`.
DesignResult DesignGainSchedule(const DesignConfig& config, const DesignOptions& options = {});

}  // namespace slung
