#include "systems/simulation/simulation_error.h"

#include "common/string_format.h"

namespace slung {

SimulationError::SimulationError(double time, const std::string& cause)
    : std::runtime_error(StrFormat("simulation failed at t = %.6g s: ", time) + cause),
      time_(time),
      cause_(cause) {}

}  // namespace slung
