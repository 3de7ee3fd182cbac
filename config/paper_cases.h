#pragma once

#include <array>
#include <string>
#include <vector>

#include "config/scenario.h"

namespace slung {

/// One column of the paper's Table 3: a trajectory of Sec. IV with one payload mass.
struct PaperCase {
  std::string name;                   ///< command-line name, e.g. "p2p-0.5"
  std::string title;                  ///< e.g. "point to point (Sec. IV-A), 0.5 kg"
  bool helix = false;                 ///< Sec. IV-B (p̈_d ≠ 0) rather than IV-A (p̈_d = 0)
  double payload_mass = 0.0;          ///< kg
  std::array<double, 5> paper_eta{};  ///< Table 3: η_x, η_y, η_z, η_α, η_β
  std::string paper_figure;           ///< "Fig. 3" … "Fig. 6"
};

/// The four cases of Table 3 in the paper's column order: p2p-0.5, p2p-1, helix-0.5, helix-1.
const std::vector<PaperCase>& PaperCases();

/// The names of PaperCases(), comma-separated (for messages).
std::string PaperCaseNames();

/// The case of PaperCases() called `name`, or nullptr.
const PaperCase* FindPaperCase(const std::string& name);

/// The scenario of `paper_case` flown with `controller`: every value the
/// default of Scenario (the paper's where it gives one, docs/scenarios.md) except payload,
/// trajectory and initial position; identical to examples/scenarios/paper-*.yaml with
/// controller.type set (tested). Throws std::invalid_argument for another controller.
Scenario MakePaperScenario(const PaperCase& paper_case, ControllerType controller);

}  // namespace slung
