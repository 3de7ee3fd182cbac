#pragma once

// Runs the slung executable as a user would, for the command-line tests.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "slung_source_paths.h"

namespace slung::test {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs the shell command line `command` (stdout and stderr captured).
inline CommandResult RunCommand(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

/// Runs `script` with bash (stdout and stderr captured); "$SLUNG" in it is build/bin/slung.
inline CommandResult Shell(const std::string& script) {
  std::string quoted = "'";
  for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  return RunCommand("SLUNG=" + std::string(SLUNG_BINARY_DIR) + "/bin/slung bash -c " + quoted);
}

/// Runs `build/bin/slung ARGS` (with optional leading environment assignments `env`).
inline CommandResult Slung(const std::string& args, const std::string& env = "") {
  return RunCommand(env + (env.empty() ? "" : " ") + std::string(SLUNG_BINARY_DIR) + "/bin/slung " +
                    args);
}

/// The whole contents of the file at `path` ("" if it cannot be read).
inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace slung::test
