#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <optional>
#include <string>

#include "common/temporary_registry.h"

namespace slung {

/// A file could not be written or read; what() names the path and the system's reason.
class FileError : public std::runtime_error {
 public:
  FileError(std::string path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct AtomicWriteOptions {
  /// fsync the data (and the directory after the rename) so the file survives a power cut;
  /// off by default because results can be regenerated and fsync is slow on some disks.
  bool fsync = false;
};

/// A file written in pieces that appears at `path` all at once: the pieces go to a new temporary
/// file in the same directory, and Commit() renames it over `path`. Destroying an uncommitted
/// writer removes the temporary file, so readers see the old file or the complete new one.
/// Errors throw FileError naming `path`.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path, AtomicWriteOptions options = {});
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Appends `size` bytes to the temporary file.
  void Write(const char* data, size_t size);
  void Write(const std::string& text) { Write(text.data(), text.size()); }
  /// Closes the temporary file and renames it over `path` (fsync first if asked).
  void Commit();

 private:
  [[noreturn]] void Fail(const std::string& what, int err);

  std::string path_;
  AtomicWriteOptions options_;
  std::string temp_;
  std::optional<TemporaryRegistration> registration_;
  int fd_ = -1;
};

/// Writes `contents` to `path` atomically: into a new temporary file in the same directory
/// (so the rename cannot cross file systems), then rename(2) over `path`. Readers see either
/// the old file or the complete new one, never a partial file. On any failure the temporary
/// file is removed and FileError is thrown naming `path`. The new file gets mode 0666 & ~umask.
void WriteFileAtomically(const std::string& path, const std::string& contents,
                         const AtomicWriteOptions& options = {});

/// `value.dump(2)` plus a final newline, written atomically.
void WriteJson(const std::string& path, const nlohmann::json& value,
               const AtomicWriteOptions& options = {});

/// Reads a whole file; FileError if it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace slung
