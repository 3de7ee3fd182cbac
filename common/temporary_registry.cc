#include "common/temporary_registry.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace slung {
namespace {

constexpr int kSlots = 128;
constexpr int kMaxDepth = 24;

enum SlotState : int { kFree = 0, kFilling = 1, kActive = 2, kRemoving = 3 };

// Fixed storage: the handler may read it at any time, so nothing here is ever reallocated.
// Constant-initialised to zeros (kFree), so the 512 kB stay untouched until a slot is used:
// a dynamic initialiser would fault in all 128 pages at the start of every command.
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX]{};
};
constinit Slot g_slots[kSlots];
constinit std::atomic<int> g_deferrals{0};
constinit std::atomic<int> g_pending_signal{0};
constinit std::atomic<bool> g_installed{false};

// Removes `name` relative to `dir_fd`: unlink, or empty the directory and rmdir it.
bool RemoveAt(int dir_fd, const char* name, int depth) {
  if (::unlinkat(dir_fd, name, 0) == 0 || errno == ENOENT) return true;
  if (errno != EISDIR && errno != EPERM) return false;
  if (depth >= kMaxDepth) return false;
  // Other threads may still be creating files in it: a few passes until rmdir succeeds.
  for (int pass = 0; pass < 8; ++pass) {
    const int fd = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return errno == ENOENT;
    alignas(8) char buffer[2048];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof(buffer));
      if (n <= 0) break;
      for (long offset = 0; offset < n;) {
        struct Entry {
          unsigned long long ino;
          long long off;
          unsigned short reclen;
          unsigned char type;
          char name[1];
        };
        const Entry* e = reinterpret_cast<const Entry*>(buffer + offset);
        offset += e->reclen;
        if (std::strcmp(e->name, ".") == 0 || std::strcmp(e->name, "..") == 0) continue;
        RemoveAt(fd, e->name, depth + 1);
      }
    }
    ::close(fd);
    if (::unlinkat(dir_fd, name, AT_REMOVEDIR) == 0 || errno == ENOENT) return true;
    if (errno != ENOTEMPTY && errno != EEXIST) return false;
  }
  return false;
}

void CleanUpAll() {
  for (Slot& slot : g_slots) {
    // Claimed first, so that no thread reuses the slot while its path is read.
    int expected = kActive;
    if (slot.state.compare_exchange_strong(expected, kRemoving)) RemoveTreeSignalSafe(slot.path);
  }
}

void OnSignal(int sig) {
  if (g_deferrals.load() > 0) {
    g_pending_signal.store(sig);
    return;
  }
  const int saved = errno;
  CleanUpAll();
  errno = saved;
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered when the handler returns: the usual "killed by signal" status
}

bool ProcessIsGone(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// The PID after `marker` in `name` (-1 if `marker` is absent or not followed by digits and
// `separator`).
long PidAfter(const std::string& name, const std::string& marker, char separator, bool prefix) {
  const size_t at =
      prefix ? (name.rfind(marker, 0) == 0 ? 0 : std::string::npos) : name.find(marker);
  if (at == std::string::npos) return -1;
  size_t i = at + marker.size();
  long pid = 0;
  size_t digits = 0;
  for (; i < name.size() && name[i] >= '0' && name[i] <= '9' && digits < 10; ++i, ++digits) {
    pid = pid * 10 + (name[i] - '0');
  }
  if (digits == 0 || i >= name.size() || name[i] != separator) return -1;
  return pid;
}

}  // namespace

void InstallTemporaryCleanup() {
  if (g_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    ::sigaction(sig, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;  // e.g. started under nohup
    ::sigaction(sig, &action, nullptr);
  }
}

TemporaryRegistration::TemporaryRegistration(const std::string& path) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  if (ec || absolute.size() >= PATH_MAX) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slots[i].path, absolute.c_str(), absolute.size() + 1);
      g_slots[i].state.store(kActive, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

void TemporaryRegistration::Release() {
  if (slot_ < 0) return;
  int expected = kActive;  // a slot the handler has claimed stays claimed
  g_slots[slot_].state.compare_exchange_strong(expected, kFree);
  slot_ = -1;
}

SignalCleanupDeferral::SignalCleanupDeferral() { g_deferrals.fetch_add(1); }

SignalCleanupDeferral::~SignalCleanupDeferral() {
  if (g_deferrals.fetch_sub(1) == 1) {
    const int sig = g_pending_signal.exchange(0);
    if (sig != 0) ::raise(sig);
  }
}

std::string TemporaryPidTag() { return std::to_string(static_cast<long>(::getpid())); }

int RemoveStaleTemporaries(const std::string& directory) {
  namespace fs = std::filesystem;
  int removed = 0;
  std::error_code ec;
  fs::directory_iterator it(directory.empty() ? "." : directory, ec);
  if (ec) return 0;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    long pid = PidAfter(name, ".tmp-", '-', false);
    if (pid < 0) pid = PidAfter(name, ".slung-stage-", '-', true);
    if (pid < 0) pid = PidAfter(name, "slung_plot_", '_', true);
    if (!ProcessIsGone(pid)) continue;
    std::error_code remove_ec;
    fs::remove_all(it->path(), remove_ec);
    if (!remove_ec) ++removed;
  }
  return removed;
}

bool RemoveTreeSignalSafe(const char* path) { return RemoveAt(AT_FDCWD, path, 0); }

}  // namespace slung
