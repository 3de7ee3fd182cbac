#include "common/staged_output.h"

#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <system_error>
#include <utility>
#include <vector>

#include "common/atomic_file.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

// The nearest ancestor of `path` (or `path` itself) that exists; FileError if one of them
// exists and is not a directory.
fs::path NearestExistingDirectory(const std::string& target) {
  fs::path p = fs::absolute(fs::path(target)).lexically_normal();
  std::error_code ec;
  for (;;) {
    const fs::file_status status = fs::status(p, ec);
    if (fs::exists(status)) {
      if (!fs::is_directory(status)) {
        throw FileError(target, "cannot create output directory: '" + p.string() +
                                    "' exists and is not a directory");
      }
      return p;
    }
    if (!p.has_parent_path() || p.parent_path() == p) return p;
    p = p.parent_path();
  }
}

void Validate(const std::string& target) {
  if (target.empty()) throw FileError(target, "the output path is empty");
  if (target.size() > StagedOutput::kMaxTargetLength) {
    throw FileError(target.substr(0, 60) + "...",
                    "the output path is " + std::to_string(target.size()) +
                        " characters long (at most " +
                        std::to_string(StagedOutput::kMaxTargetLength) + ")");
  }
  for (const fs::path& part : fs::path(target)) {
    if (part.string().size() > NAME_MAX) {
      throw FileError(target, "a component of the output path is longer than " +
                                  std::to_string(NAME_MAX) + " characters");
    }
  }
}

std::string StagingName() {
  static std::atomic<unsigned> counter{0};
  static thread_local std::mt19937 rng{std::random_device{}()};
  return ".slung-stage-" + TemporaryPidTag() + "-" + std::to_string(counter.fetch_add(1)) + "-" +
         std::to_string(rng() % 1000000);
}

void RenameOrThrow(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) {
    throw FileError(to.string(),
                    "cannot move the new output into place: " + std::string(std::strerror(errno)));
  }
}

// Staging directory -> target, for WithFinalPaths (kept after destruction: the error that
// ended a StagedOutput's life is reported after it).
std::mutex g_names_mutex;
std::vector<std::pair<std::string, std::string>>& StagingNames() {
  static std::vector<std::pair<std::string, std::string>> names;
  return names;
}

}  // namespace

std::string WithFinalPaths(std::string message) {
  const std::lock_guard<std::mutex> lock(g_names_mutex);
  for (const auto& [staging, target] : StagingNames()) {
    for (size_t at = message.find(staging); at != std::string::npos;
         at = message.find(staging, at + target.size())) {
      message.replace(at, staging.size(), target);
    }
  }
  return message;
}

StagedOutput::StagedOutput(std::string target) : target_(std::move(target)) {
  Validate(target_);
  const fs::path home = NearestExistingDirectory(target_);
  std::error_code ec;
  target_existed_ = fs::equivalent(home, fs::absolute(target_), ec) && !ec;
  RemoveStaleTemporaries(home.string());
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path candidate = home / StagingName();
    if (::mkdir(candidate.c_str(), 0777) == 0) {
      staging_ = candidate.string();
      break;
    }
    if (errno != EEXIST) {
      throw FileError(
          target_, "cannot write in '" + home.string() + "': " + std::string(std::strerror(errno)));
    }
  }
  if (staging_.empty()) throw FileError(target_, "cannot create a staging directory");
  registration_.emplace(staging_);
  const std::lock_guard<std::mutex> lock(g_names_mutex);
  StagingNames().emplace_back(staging_, target_);
}

StagedOutput::~StagedOutput() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string StagedOutput::Staged(const std::string& relative) const {
  return (fs::path(staging_) / relative).string();
}

std::string StagedOutput::Final(const std::string& staged_path) const {
  const fs::path relative = fs::path(staged_path).lexically_relative(staging_);
  if (relative.empty() || *relative.begin() == "..") return staged_path;
  return (fs::path(target_) / relative).lexically_normal().string();
}

void StagedOutput::Commit() {
  if (committed_) throw FileError(target_, "output set committed twice");
  const SignalCleanupDeferral hold;
  std::error_code ec;
  if (!target_existed_ && !fs::exists(target_, ec)) {
    const fs::path parent = fs::absolute(target_).parent_path();
    fs::create_directories(parent, ec);
    if (ec) throw FileError(parent.string(), "cannot create the directory: " + ec.message());
    if (::rename(staging_.c_str(), fs::absolute(target_).c_str()) == 0) {
      committed_ = true;
      registration_.reset();
      return;
    }
  }
  MoveEntriesIntoTarget();
  committed_ = true;
  registration_.reset();
  fs::remove_all(staging_, ec);
}

void StagedOutput::MoveEntriesIntoTarget() {
  std::error_code ec;
  fs::create_directories(target_, ec);
  if (!fs::is_directory(target_, ec)) {
    throw FileError(target_, "exists and is not a directory");
  }
  std::vector<fs::path> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(staging_)) entries.push_back(e.path());
  // Old directories replaced by new ones go here first and are removed with the staging area.
  const fs::path replaced = fs::path(staging_) / ".replaced";
  int count = 0;
  for (const fs::path& from : entries) {
    const fs::path to = fs::path(target_) / from.filename();
    const fs::file_status old = fs::symlink_status(to, ec);
    const bool new_is_dir = fs::is_directory(from, ec);
    if (fs::exists(old) && (new_is_dir || fs::is_directory(old))) {
      fs::create_directories(replaced, ec);
      RenameOrThrow(to, replaced / std::to_string(count++));
    }
    RenameOrThrow(from, to);
  }
}

}  // namespace slung
