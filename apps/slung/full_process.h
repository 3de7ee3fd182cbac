#pragma once

#include <string>
#include <vector>

namespace slung::cli {

/// The options of `slung design`.
struct DesignCommandOptions {
  std::string config;
  std::string out;
  int jobs = 0;
  std::string plots;
  bool quiet = false;
  std::vector<std::string> sets;
};

/// Runs `slung design` in slung-full, the program that links the optimisers (Ipopt, NLopt).
int RunDesignCommand(const DesignCommandOptions& options);

/// `slung` links neither MPI nor the optimisers, so that every other command starts without
/// loading them: for `design`, and for `sweep` under an MPI launcher, it replaces itself
/// (execv) with slung-full, built from the same sources beside it, with the same arguments.
/// In slung-full this does nothing. Returns only when the command stays in this process.
void HandOffToFullProcess(int argc, char** argv);

}  // namespace slung::cli
