// Flies a scenario file with the whole library (slung::slung): config, closed loop, analysis.
//   fly_scenario SCENARIO.yaml
// Prints the final position error and mass estimate; exit 0 if the flight ended normally.
#include <cstdio>
#include <exception>

#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fly_scenario SCENARIO.yaml\n");
    return 2;
  }
  try {
    const slung::Scenario scenario = slung::LoadScenario(argv[1]);
    const slung::FlightResult flight = slung::RunScenario(scenario);
    const nlohmann::json summary = slung::MakeSummary(scenario, flight);
    std::printf("%s: flew %.1f s, final position error %.4f m, final mass estimate %.4f kg\n",
                scenario.name.c_str(), flight.simulated_time,
                summary["final_position_error"]["norm"].get<double>(),
                summary["final_mass_estimate"].get<double>());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fly_scenario: %s\n", e.what());
    return 1;
  }
}
