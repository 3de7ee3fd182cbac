#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "systems/framework/time_series.h"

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

/// Writes `contents` to `path` atomically: into a new temporary file in the same directory
/// (so the rename cannot cross file systems), then rename(2) over `path`. Readers see either
/// the old file or the complete new one, never a partial file. On any failure the temporary
/// file is removed and FileError is thrown naming `path`. The new file gets mode 0666 & ~umask.
void WriteFileAtomically(const std::string& path, const std::string& contents,
                         const AtomicWriteOptions& options = {});

/// CSV text of `series`: a header row "t,<labels...>" (columns without labels are named
/// c0, c1, ...) and one row per sample, every number printed with printf "%.<digits>g" in the
/// C locale, so the same inputs always give the same bytes. NaN and infinities print as
/// nan, inf, -inf. Lines end in '\n'.
std::string FormatCsv(const TimeSeries& series, int significant_digits = 10);

/// FormatCsv written atomically to `path`.
void WriteCsv(const std::string& path, const TimeSeries& series, int significant_digits = 10,
              const AtomicWriteOptions& options = {});

/// Parses CSV text as written by FormatCsv (first column is time; header gives the labels).
/// Throws std::invalid_argument naming `source` and the line on malformed input.
TimeSeries ParseCsv(const std::string& text, const std::string& source = "<csv>");

/// Reads and parses a CSV file; FileError if it cannot be read.
TimeSeries ReadCsv(const std::string& path);

/// `value.dump(2)` plus a final newline, written atomically.
void WriteJson(const std::string& path, const nlohmann::json& value,
               const AtomicWriteOptions& options = {});

/// Reads a whole file; FileError if it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace slung
