#include "analysis/csv_stream_writer.h"

#include <stdexcept>
#include <utility>

#include "analysis/time_series_csv.h"

namespace slung {

CsvStreamWriter::CsvStreamWriter(std::string path, int width,
                                 const std::vector<std::string>& labels, int significant_digits,
                                 AtomicWriteOptions options, PieceObserver observer)
    : width_(width),
      digits_(significant_digits),
      observer_(std::move(observer)),
      file_(std::move(path), options) {
  if (significant_digits < 1 || significant_digits > 17) {
    throw std::invalid_argument("CsvStreamWriter: significant digits must be in [1, 17]");
  }
  if (!labels.empty() && static_cast<int>(labels.size()) != width) {
    throw std::invalid_argument("CsvStreamWriter: labels do not match the width");
  }
  buffer_ = CsvHeader(width, labels);
  thread_ = std::thread(&CsvStreamWriter::Run, this);
}

CsvStreamWriter::~CsvStreamWriter() { Stop(); }  // file_ then removes an uncommitted file

void CsvStreamWriter::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void CsvStreamWriter::RethrowWriterError() {
  if (error_) std::rethrow_exception(error_);
}

void CsvStreamWriter::Append(TimeSeries piece) {
  if (piece.width() != width_) {
    throw std::invalid_argument("CsvStreamWriter::Append: a piece of another width");
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (committed_ || closing_) throw std::logic_error("CsvStreamWriter::Append after Commit");
  changed_.wait(lock, [this] { return error_ || pending_.size() < kMaxPending; });
  RethrowWriterError();
  pending_.push_back(std::move(piece));
  lock.unlock();
  changed_.notify_all();
}

void CsvStreamWriter::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return closing_ || !pending_.empty(); });
    if (pending_.empty()) break;  // closing, and nothing left
    TimeSeries piece = std::move(pending_.front());
    lock.unlock();  // format without holding the lock: the producer goes on meanwhile
    try {
      AppendCsvRows(piece, digits_, &buffer_, &file_);
      if (observer_) observer_(piece);
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      pending_.clear();
      changed_.notify_all();
      break;
    }
    piece = TimeSeries();  // free its rows outside the lock
    lock.lock();
    pending_.pop_front();
    changed_.notify_all();
  }
}

void CsvStreamWriter::Commit() {
  if (committed_) throw std::logic_error("CsvStreamWriter::Commit called twice");
  Stop();  // the thread writes every queued piece before it ends
  RethrowWriterError();
  file_.Write(buffer_);
  buffer_.clear();
  file_.Commit();
  committed_ = true;
}

}  // namespace slung
