#include "systems/simulation/simulation_error.h"

#include <cstdio>

namespace slung {
namespace {
std::string Format(double time, const std::string& cause) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "simulation failed at t = %.6g s: ", time);
  return buffer + cause;
}
}  // namespace

SimulationError::SimulationError(double time, const std::string& cause)
    : std::runtime_error(Format(time, cause)), time_(time), cause_(cause) {}

}  // namespace slung
