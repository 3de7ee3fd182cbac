#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/atomic_file.h"
#include "systems/framework/time_series.h"

namespace slung {

/// A CSV file written while its rows are still being produced: Append() hands over pieces of a
/// series, in order, and a thread of the writer's own formats them (AppendCsvRows) and writes
/// them to the temporary file, so that on a second core formatting overlaps the work that
/// produces the rows. Commit() waits for the last row and renames the file into place. The bytes
/// are WriteCsv's of the pieces put end to end, whatever the timing of the two threads.
///
/// At most kMaxPending pieces wait at a time (Append blocks while they do), so memory stays
/// bounded by the pieces' size. Destroying an uncommitted writer stops its thread and removes
/// the temporary file: an output set stays all-or-nothing. An error of the writing thread
/// (FileError: disk full, ...) or of the observer is thrown by the next Append or by Commit.
class CsvStreamWriter {
 public:
  static constexpr int kMaxPending = 8;

  /// Also called, on the writing thread, with every piece in order once it is written (work on
  /// the rows that should not hold up their producer either).
  using PieceObserver = std::function<void(const TimeSeries& piece)>;

  /// The header row ("t,<labels...>") for rows of `width` values; `significant_digits` in
  /// [1, 17] as for WriteCsv.
  CsvStreamWriter(std::string path, int width, const std::vector<std::string>& labels,
                  int significant_digits = 10, AtomicWriteOptions options = {},
                  PieceObserver observer = nullptr);
  ~CsvStreamWriter();
  CsvStreamWriter(const CsvStreamWriter&) = delete;
  CsvStreamWriter& operator=(const CsvStreamWriter&) = delete;

  /// Queues `piece` (rows of width() values, after the rows queued before).
  void Append(TimeSeries piece);
  /// Writes what is queued, closes and renames the file over its path. Once only.
  void Commit();
  int width() const { return width_; }

 private:
  void Run();
  void Stop();
  void RethrowWriterError();

  int width_;
  int digits_;
  PieceObserver observer_;
  AtomicFileWriter file_;
  std::string buffer_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<TimeSeries> pending_;
  bool closing_ = false;
  bool committed_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace slung
