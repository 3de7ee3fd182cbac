#pragma once

#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "systems/framework/time_series.h"

namespace slung {

/// CSV text of `series`: a header row "t,<labels...>" (columns without labels are named
/// c0, c1, ...) and one row per sample, every number as printf "%.<digits>g" prints it in the
/// C locale (AppendSignificant), so the same inputs always give the same bytes. NaN and infinities
/// print as nan, inf, -inf. Lines end in '\n'.
std::string FormatCsv(const TimeSeries& series, int significant_digits = 10);

/// FormatCsv's header row ("t,<labels...>\n") of a series of `width` columns labelled `labels`.
std::string CsvHeader(int width, const std::vector<std::string>& labels);

/// Formats the rows of `series` (FormatCsv's bytes, without the header) into `buffer` and hands
/// it to `writer` whenever it holds kCsvChunkBytes or more; what is left stays in `buffer`.
inline constexpr size_t kCsvChunkBytes = 1 << 16;
void AppendCsvRows(const TimeSeries& series, int significant_digits, std::string* buffer,
                   AtomicFileWriter* writer);

/// FormatCsv's bytes written atomically to `path`, streamed through one reused buffer (no
/// whole-file string: memory beyond the series itself stays constant).
void WriteCsv(const std::string& path, const TimeSeries& series, int significant_digits = 10,
              const AtomicWriteOptions& options = {});

/// Parses CSV text as written by FormatCsv (first column is time; header gives the labels).
/// Throws std::invalid_argument naming `source` and the line on malformed input.
TimeSeries ParseCsv(const std::string& text, const std::string& source = "<csv>");

/// Reads and parses a CSV file; FileError if it cannot be read.
TimeSeries ReadCsv(const std::string& path);

}  // namespace slung
