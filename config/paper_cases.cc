#include "config/paper_cases.h"

#include <memory>
#include <stdexcept>

#include "systems/controllers/paper_gain_schedule.h"

namespace slung {

const std::vector<PaperCase>& PaperCases() {
  static const std::vector<PaperCase> cases = {
      {"p2p-0.5",
       "point to point (Sec. IV-A), 0.5 kg",
       false,
       0.5,
       {0.65, 0.65, 0.51, 2.30, 2.30},
       "Fig. 3"},
      {"p2p-1",
       "point to point (Sec. IV-A), 1 kg",
       false,
       1.0,
       {0.67, 0.67, 0.29, 1.38, 1.39},
       "Fig. 4"},
      {"helix-0.5",
       "helix (Sec. IV-B), 0.5 kg",
       true,
       0.5,
       {0.04, 0.03, 0.39, 0.52, 0.74},
       "Fig. 5"},
      {"helix-1", "helix (Sec. IV-B), 1 kg", true, 1.0, {0.06, 0.06, 0.07, 0.63, 0.79}, "Fig. 6"},
  };
  return cases;
}

std::string PaperCaseNames() {
  std::string names;
  for (const PaperCase& c : PaperCases()) names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

const PaperCase* FindPaperCase(const std::string& name) {
  for (const PaperCase& c : PaperCases()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

Scenario MakePaperScenario(const PaperCase& paper_case, ControllerType controller) {
  Scenario s;
  const std::string mass = paper_case.payload_mass == 1.0 ? "1kg" : "0.5kg";
  s.name = std::string(paper_case.helix ? "paper-helix-" : "paper-p2p-") + mass;
  s.vehicle.payload_mass = paper_case.payload_mass;
  s.controller = controller;
  s.gain_schedule = std::make_shared<PaperGainSchedule>();
  if (paper_case.helix) {
    s.initial_position = Eigen::Vector3d(1.0, 0.0, 0.0);  // p_0 of Sec. IV-B
    s.trajectory.type = TrajectorySpec::Type::kHelix;
    s.trajectory.helix = HelixParameters{};  // r = 1 m, ω = 0.3 rad/s, v_z = 0.3 m/s
  } else {
    s.initial_position = Eigen::Vector3d::Zero();
    s.trajectory.type = TrajectorySpec::Type::kSetPoint;
    s.trajectory.set_point = Eigen::Vector3d::Ones();
  }
  return s;
}

}  // namespace slung
