#pragma once

#include <stdexcept>
#include <string>

namespace slung {

/// A numerical or physical failure during simulation (solver failure, NaN, a violated
/// invariant such as a slack cable). Carries the simulated time at which it was detected.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(double time, const std::string& cause);
  double time() const { return time_; }
  /// The cause without the time prefix.
  const std::string& cause() const { return cause_; }

 private:
  double time_;
  std::string cause_;
};

}  // namespace slung
