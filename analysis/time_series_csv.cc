#include "analysis/time_series_csv.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/atomic_file.h"
#include "common/string_format.h"

namespace slung {
namespace {

void CheckDigits(int significant_digits) {
  if (significant_digits < 1 || significant_digits > 17) {
    throw std::invalid_argument("FormatCsv: significant digits must be in [1, 17]");
  }
}

// Sample k as one line, written into `row` (room for width + 1 numbers); returns its end.
char* WriteRow(const TimeSeries& series, int k, int digits, char* row) {
  char* p = WriteSignificant(series.time(k), digits, row);
  for (int c = 0; c < series.width(); ++c) {
    *p++ = ',';
    p = WriteSignificant(series.value(k, c), digits, p);
  }
  *p++ = '\n';
  return p;
}

size_t RowCapacity(int width) {
  return static_cast<size_t>(width + 1) * (kMaxSignificantChars + 1) + 1;
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

double ParseNumber(const std::string& field, const std::string& source, int line) {
  const char* begin = field.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  // Accept surrounding blanks only; strtod itself understands nan and inf.
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == begin || (end && *end != '\0')) {
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": '" + field +
                                "' is not a number");
  }
  return v;
}

}  // namespace

std::string CsvHeader(int width, const std::vector<std::string>& labels) {
  std::string out = "t";
  for (int c = 0; c < width; ++c) {
    out += ',';
    if (labels.empty()) {
      out += 'c';
      out += std::to_string(c);
    } else {
      out += labels[c];
    }
  }
  out += '\n';
  return out;
}

void AppendCsvRows(const TimeSeries& series, int significant_digits, std::string* buffer,
                   AtomicFileWriter* writer) {
  CheckDigits(significant_digits);
  const size_t capacity = RowCapacity(series.width());
  if (buffer->capacity() < kCsvChunkBytes + capacity) buffer->reserve(kCsvChunkBytes + capacity);
  for (int k = 0; k < series.size(); ++k) {
    // Straight into the buffer's reserved room: no intermediate row.
    const size_t used = buffer->size();
    buffer->resize(used + capacity);
    char* end = WriteRow(series, k, significant_digits, buffer->data() + used);
    buffer->resize(static_cast<size_t>(end - buffer->data()));
    if (buffer->size() >= kCsvChunkBytes) {
      writer->Write(*buffer);
      buffer->clear();
    }
  }
}

std::string FormatCsv(const TimeSeries& series, int significant_digits) {
  CheckDigits(significant_digits);
  std::string out = CsvHeader(series.width(), series.labels());
  std::vector<char> row(RowCapacity(series.width()));
  for (int k = 0; k < series.size(); ++k) {
    out.append(row.data(), WriteRow(series, k, significant_digits, row.data()));
  }
  return out;
}

void WriteCsv(const std::string& path, const TimeSeries& series, int significant_digits,
              const AtomicWriteOptions& options) {
  CheckDigits(significant_digits);
  // Streamed through one buffer: memory stays the log's own, whatever the flight's length.
  std::string chunk = CsvHeader(series.width(), series.labels());
  AtomicFileWriter writer(path, options);
  AppendCsvRows(series, significant_digits, &chunk, &writer);
  writer.Write(chunk);
  writer.Commit();
}

TimeSeries ParseCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) {
      header = SplitCommas(line);
      break;
    }
  }
  if (header.empty()) throw std::invalid_argument(source + ": no header row");
  std::vector<std::string> labels(header.begin() + 1, header.end());
  const int width = static_cast<int>(labels.size());
  TimeSeries series(width, labels);
  Eigen::VectorXd row(width);
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCommas(line);
    if (static_cast<int>(fields.size()) != width + 1) {
      throw std::invalid_argument(source + ":" + std::to_string(line_number) + ": " +
                                  std::to_string(fields.size()) + " fields, header has " +
                                  std::to_string(width + 1));
    }
    const double t = ParseNumber(fields[0], source, line_number);
    for (int c = 0; c < width; ++c) row[c] = ParseNumber(fields[c + 1], source, line_number);
    try {
      series.Append(t, row);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ":" + std::to_string(line_number) + ": " + e.what());
    }
  }
  return series;
}

TimeSeries ReadCsv(const std::string& path) { return ParseCsv(ReadFile(path), path); }

}  // namespace slung
