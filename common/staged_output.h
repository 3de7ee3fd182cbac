#pragma once

#include <optional>
#include <string>

#include "common/temporary_registry.h"

namespace slung {

/// One command's output set, written all-or-nothing into the directory `target`.
///
/// The constructor validates `target` before any work is done (not empty, not too long, not an
/// existing non-directory, inside a writable directory) and creates a private staging directory:
/// inside `target` if it exists, else in its nearest existing ancestor (so the final renames
/// stay on one file system and a failed run creates no `target`). The command writes every file
/// under staging(); Commit() moves them into `target` at the end: a missing `target` is the
/// staging directory renamed; otherwise each top-level file is renamed over its old version and
/// each top-level directory (plots/, figures/, ...) replaces the old one whole. Files of
/// `target` the set does not contain are left alone.
///
/// Without Commit() (an exception, exit 2/3, SIGINT/SIGTERM/SIGHUP after
/// InstallTemporaryCleanup()) the staging directory is removed and `target` is untouched. The
/// staging directory's name carries the PID, so one left by a killed process is removed by the
/// next StagedOutput in the same place. Errors throw FileError naming the path.
class StagedOutput {
 public:
  explicit StagedOutput(std::string target);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  /// The directory that receives the set.
  const std::string& target() const { return target_; }
  /// Where the command writes (a private directory, created).
  const std::string& staging() const { return staging_; }
  /// staging()/relative.
  std::string Staged(const std::string& relative) const;
  /// The path `staged_path` (under staging()) will have after Commit(), under target().
  std::string Final(const std::string& staged_path) const;
  /// Moves the set into target(); signals are held back until it is done. Once only.
  void Commit();

  /// The longest accepted target path: room is left for the staging name and the files below.
  static constexpr size_t kMaxTargetLength = 3584;

 private:
  void MoveEntriesIntoTarget();

  std::string target_;
  std::string staging_;
  bool target_existed_ = false;
  bool committed_ = false;
  std::optional<TemporaryRegistration> registration_;
};

/// `message` with every staging directory of this process replaced by its target, so that an
/// error about a staged file names the path the user asked for.
std::string WithFinalPaths(std::string message);

}  // namespace slung
