#pragma once

#include <stdexcept>

namespace slung {

/// Bad user input in a configuration file (scenario, gain schedule, design, sweep): what()
/// names the file, the key path and what was expected. The command-line tool maps it to exit
/// code 2.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace slung
