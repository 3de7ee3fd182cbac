#pragma once

#include <string>

namespace slung {

/// Temporary files and directories that must not outlive the process: they are removed when
/// SIGINT, SIGTERM or SIGHUP ends it (after InstallTemporaryCleanup()), and those left by a
/// process that died otherwise (SIGKILL, power cut) carry its PID in their name, so that
/// RemoveStaleTemporaries() can remove them on the next run.
///
/// The signal handler only walks a fixed table of registered paths and removes them with
/// async-signal-safe system calls (openat, getdents64, unlinkat), then re-raises the signal.

/// Installs the cleanup handler for SIGINT, SIGTERM and SIGHUP. Idempotent.
void InstallTemporaryCleanup();

/// Registers `path` (made absolute) for removal on a signal until destroyed or released.
/// The registration never removes anything by itself. Best effort: beyond 128 registrations at
/// once the extra ones are not removed on a signal (the stale-temporary sweep still is).
class TemporaryRegistration {
 public:
  explicit TemporaryRegistration(const std::string& path);
  ~TemporaryRegistration() { Release(); }
  TemporaryRegistration(const TemporaryRegistration&) = delete;
  TemporaryRegistration& operator=(const TemporaryRegistration&) = delete;
  /// Forgets the path (it was renamed into place or removed).
  void Release();

 private:
  int slot_ = -1;
};

/// While one exists, a cleanup signal is held back and re-raised when the last one is
/// destroyed, so that a set of renames (StagedOutput::Commit) is never cut in half.
class SignalCleanupDeferral {
 public:
  SignalCleanupDeferral();
  ~SignalCleanupDeferral();
  SignalCleanupDeferral(const SignalCleanupDeferral&) = delete;
  SignalCleanupDeferral& operator=(const SignalCleanupDeferral&) = delete;
};

/// "<pid>" as the marker part of temporary names: ".tmp-<pid>-", ".slung-stage-<pid>-",
/// "slung_plot_<pid>_".
std::string TemporaryPidTag();

/// Removes, in `directory`, the temporaries of slung processes that no longer exist: entries
/// whose name contains ".tmp-PID-", or starts with ".slung-stage-PID-" or "slung_plot_PID_",
/// with PID not a live process. Returns how many were removed; never throws.
int RemoveStaleTemporaries(const std::string& directory);

/// Removes `path` and, if it is a directory, everything below it, using only async-signal-safe
/// calls. Returns true if nothing is left.
bool RemoveTreeSignalSafe(const char* path);

}  // namespace slung
