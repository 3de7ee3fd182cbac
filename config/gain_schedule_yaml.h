#pragma once

#include <memory>
#include <string>

#include "systems/controllers/gain_schedule.h"

namespace slung {

/// Reading and writing gain schedules as YAML. Schema:
///
///   type: paper            # PaperGainSchedule (Table 2); no other keys
///
///   type: knots            # KnotGainSchedule
///   interpolation: linear  # or monotone_cubic (default linear)
///   knots:
///     - {mass: 0.0, kpq: [1, 1, 6], kdq: [3, 3, 7], kpl: [0, 0], kdl: [0, 0], km: 0.333}
///     - ...
///
/// Masses in kg, ≥ 0 and strictly increasing; every gain finite and ≥ 0. Unknown keys are
/// errors (a misspelt key would otherwise silently leave a gain at its default).
/// Errors are ConfigError naming the source, the key path (e.g. "knots[2].kdq"), the
/// expected value or range and, for an unknown key, the nearest valid one.

/// Parses YAML text; `source` names it in error messages (e.g. the file name).
std::unique_ptr<GainSchedule> ParseGainSchedule(const std::string& yaml_text,
                                                const std::string& source = "<string>");

/// Loads a schedule from a YAML file.
std::unique_ptr<GainSchedule> LoadGainSchedule(const std::string& path);

/// The YAML text of `schedule` (PaperGainSchedule or KnotGainSchedule; other types throw
/// std::invalid_argument: sample them into a KnotGainSchedule first). Numbers are written with
/// 17 significant digits, so Parse(Emit(s)) reproduces s exactly.
std::string EmitGainSchedule(const GainSchedule& schedule);

/// Writes EmitGainSchedule(schedule) to `path` with WriteFileAtomically (a reader never sees a
/// half-written file); FileError if it cannot.
void SaveGainSchedule(const GainSchedule& schedule, const std::string& path);

}  // namespace slung
