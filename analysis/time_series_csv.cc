#include "analysis/time_series_csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "common/atomic_file.h"

namespace slung {
namespace {

void AppendNumber(double v, int digits, std::string* out) {
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  if (std::isinf(v)) {
    *out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buffer[64];
  // snprintf formats in the C locale unless the program called setlocale(LC_NUMERIC, ...).
  const int n = std::snprintf(buffer, sizeof(buffer), "%.*g", digits, v);
  out->append(buffer, static_cast<size_t>(n));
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

std::string FormatCsv(const TimeSeries& series, int significant_digits) {
  if (significant_digits < 1 || significant_digits > 17) {
    throw std::invalid_argument("FormatCsv: significant digits must be in [1, 17]");
  }
  std::string out = "t";
  for (int c = 0; c < series.width(); ++c) {
    out += ',';
    if (series.labels().empty()) {
      out += 'c';
      out += std::to_string(c);
    } else {
      out += series.labels()[c];
    }
  }
  out += '\n';
  out.reserve(out.size() + static_cast<size_t>(series.size()) * (series.width() + 1) * 12);
  for (int k = 0; k < series.size(); ++k) {
    AppendNumber(series.time(k), significant_digits, &out);
    for (int c = 0; c < series.width(); ++c) {
      out += ',';
      AppendNumber(series.value(k, c), significant_digits, &out);
    }
    out += '\n';
  }
  return out;
}

void WriteCsv(const std::string& path, const TimeSeries& series, int significant_digits,
              const AtomicWriteOptions& options) {
  WriteFileAtomically(path, FormatCsv(series, significant_digits), options);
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
