// `slung`'s hand-off to slung-full (apps/slung/full_process.h): the commands that need MPI or
// the optimisers run there, so the others load neither.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "apps/slung/cli_common.h"
#include "apps/slung/full_process.h"

namespace slung::cli {
namespace {

// slung-full beside this executable (the build tree's bin/ or the installed bindir).
std::string FullProcessPath() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "slung-full";  // found through PATH by execvp
  return (self.parent_path() / "slung-full").string();
}

}  // namespace

void HandOffToFullProcess(int argc, char** argv) {
  if (argc < 2) return;
  const std::string command = argv[1];
  const bool needs_full = command == "design" ||
#ifdef SLUNG_MPI_IN_FULL_PROCESS
                          (command == "sweep" && LaunchedByMpiLauncher()) ||
#endif
                          false;
  if (!needs_full) return;
  const std::string full = FullProcessPath();
  std::fflush(nullptr);
  ::execvp(full.c_str(), argv);
  std::fprintf(stderr, "slung: internal error: cannot run %s for `slung %s`: %s\n", full.c_str(),
               command.c_str(), std::strerror(errno));
  std::exit(kInternalError);
}

int RunDesignCommand(const DesignCommandOptions&) {
  // HandOffToFullProcess ran `design` in slung-full before the command line was parsed.
  std::fprintf(stderr, "slung: internal error: `design` runs in slung-full\n");
  return kInternalError;
}

}  // namespace slung::cli
