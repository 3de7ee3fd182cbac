#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "common/temporary_registry.h"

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

}  // namespace

FileError::FileError(std::string path, const std::string& reason)
    : std::runtime_error("'" + path + "': " + reason), path_(std::move(path)) {}

AtomicFileWriter::AtomicFileWriter(std::string path, AtomicWriteOptions options)
    : path_(std::move(path)), options_(options) {
  if (path_.empty()) throw FileError(path_, "cannot write: empty path");
  for (int attempt = 0; attempt < 16 && fd_ < 0; ++attempt) {
    temp_ = TemporaryName(path_);
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) break;
  }
  if (fd_ < 0) {
    throw FileError(path_, "cannot create a temporary file beside it: " + ErrnoText(errno));
  }
  registration_.emplace(temp_);  // removed if a signal ends the process meanwhile
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temp_.c_str());
  }
}

void AtomicFileWriter::Fail(const std::string& what, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temp_.c_str());
  registration_.reset();
  throw FileError(path_, what + ": " + ErrnoText(err));
}

void AtomicFileWriter::Write(const char* data, size_t size) {
  if (fd_ < 0) throw FileError(path_, "cannot write: the file is already committed or failed");
  while (size > 0) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail("cannot write", errno);
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
}

void AtomicFileWriter::Commit() {
  if (fd_ < 0) throw FileError(path_, "cannot commit: the file is already committed or failed");
  if (options_.fsync && ::fsync(fd_) != 0) Fail("cannot fsync", errno);
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) Fail("cannot close", errno);
  if (::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp_.c_str());
    registration_.reset();
    throw FileError(path_, "cannot rename the temporary file: " + ErrnoText(err));
  }
  registration_.reset();
  if (options_.fsync) FsyncDirectory(path_);
}

void WriteFileAtomically(const std::string& path, const std::string& contents,
                         const AtomicWriteOptions& options) {
  AtomicFileWriter writer(path, options);
  writer.Write(contents);
  writer.Commit();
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

void WriteJson(const std::string& path, const nlohmann::json& value,
               const AtomicWriteOptions& options) {
  WriteFileAtomically(path, value.dump(2) + "\n", options);
}

}  // namespace slung
