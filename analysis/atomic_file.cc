#include "analysis/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

namespace slung {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

// A name in `path`'s directory that is unlikely to exist: "<path>.tmp-<pid>-<counter>-<random>".
std::string TemporaryName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char suffix[96];
  std::snprintf(suffix, sizeof(suffix), ".tmp-%ld-%lu-%016llx", static_cast<long>(::getpid()),
                counter.fetch_add(1), static_cast<unsigned long long>(rng()));
  return path + suffix;
}

void FsyncDirectory(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the data itself is already synced
  ::fsync(fd);
  ::close(fd);
}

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

FileError::FileError(std::string path, const std::string& reason)
    : std::runtime_error("'" + path + "': " + reason), path_(std::move(path)) {}

void WriteFileAtomically(const std::string& path, const std::string& contents,
                         const AtomicWriteOptions& options) {
  if (path.empty()) throw FileError(path, "cannot write: empty path");
  std::string temp;
  int fd = -1;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    temp = TemporaryName(path);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    throw FileError(path, "cannot create a temporary file beside it: " + ErrnoText(errno));
  }
  auto fail = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    throw FileError(path, what + ": " + ErrnoText(err));
  };
  const char* data = contents.data();
  size_t remaining = contents.size();
  while (remaining > 0) {
    const ssize_t n = ::write(fd, data, remaining);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    data += n;
    remaining -= static_cast<size_t>(n);
  }
  if (options.fsync && ::fsync(fd) != 0) fail("cannot fsync", errno);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) fail("cannot close", errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file", errno);
  if (options.fsync) FsyncDirectory(path);
}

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

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(path, "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, std::string("cannot open for reading: ") + ErrnoText(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  return buffer.str();
}

TimeSeries ReadCsv(const std::string& path) { return ParseCsv(ReadFile(path), path); }

void WriteJson(const std::string& path, const nlohmann::json& value,
               const AtomicWriteOptions& options) {
  WriteFileAtomically(path, value.dump(2) + "\n", options);
}

}  // namespace slung
