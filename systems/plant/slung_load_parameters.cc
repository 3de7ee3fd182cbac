#include "systems/plant/slung_load_parameters.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace slung {
namespace {

void RequirePositiveFinite(const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "SlungLoadParameters." << field << " = " << value
          << " is invalid: expected a positive, finite value (0 < " << field << " < inf)";
  throw std::invalid_argument(message.str());
}

}  // namespace

void SlungLoadParameters::Validate() const {
  RequirePositiveFinite("quadrotor_mass", quadrotor_mass);
  RequirePositiveFinite("payload_mass", payload_mass);
  RequirePositiveFinite("cable_length", cable_length);
  RequirePositiveFinite("gravity", gravity);
  RequirePositiveFinite("inertia_diagonal[0]", inertia_diagonal[0]);
  RequirePositiveFinite("inertia_diagonal[1]", inertia_diagonal[1]);
  RequirePositiveFinite("inertia_diagonal[2]", inertia_diagonal[2]);
  if (!(cable_restitution >= 0.0 && cable_restitution <= 1.0)) {
    std::ostringstream message;
    message << "SlungLoadParameters.cable_restitution = " << cable_restitution
            << " is invalid: expected 0 <= cable_restitution <= 1";
    throw std::invalid_argument(message.str());
  }
  if (std::isnan(ground_height) || ground_height == std::numeric_limits<double>::infinity()) {
    std::ostringstream message;
    message << "SlungLoadParameters.ground_height = " << ground_height
            << " is invalid: expected a finite height or -inf (no ground)";
    throw std::invalid_argument(message.str());
  }
}

}  // namespace slung
