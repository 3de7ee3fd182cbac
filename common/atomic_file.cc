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
  TemporaryRegistration registration(temp);  // removed if a signal ends the process meanwhile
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
