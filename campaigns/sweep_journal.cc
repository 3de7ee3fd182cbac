#include "campaigns/sweep_journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "config/config_error.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

nlohmann::json NumberToJson(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

std::optional<double> NumberFromJson(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return std::nullopt;
}

}  // namespace

std::string SweepFlightToJsonLine(const SweepFlight& flight) {
  nlohmann::json j;
  j["index"] = flight.index;
  j["seed"] = flight.seed;
  j["status"] = flight.status;
  j["reason"] = flight.reason;
  nlohmann::json metrics = nlohmann::json::array();
  for (double v : flight.metrics) metrics.push_back(NumberToJson(v));
  j["metrics"] = metrics;
  // nlohmann prints doubles in the shortest form that parses back to the same value.
  return j.dump();
}

std::optional<SweepFlight> SweepFlightFromJsonLine(const std::string& line, size_t metric_count) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return std::nullopt;
  for (const char* key : {"index", "seed", "status", "reason", "metrics"}) {
    if (!j.contains(key)) return std::nullopt;
  }
  if (!j["index"].is_number_integer() || !j["seed"].is_number_unsigned() ||
      !j["status"].is_string() || !j["reason"].is_string() || !j["metrics"].is_array() ||
      j["metrics"].size() != metric_count) {
    return std::nullopt;
  }
  // An index beyond int would wrap onto another flight's.
  const std::int64_t index = j["index"].get<std::int64_t>();
  if (index < 0 || index > std::numeric_limits<int>::max()) return std::nullopt;
  SweepFlight flight;
  flight.index = static_cast<int>(index);
  flight.seed = j["seed"].get<std::uint64_t>();
  flight.status = j["status"].get<std::string>();
  flight.reason = j["reason"].get<std::string>();
  if (flight.status != "ok" && flight.status != "threshold" && flight.status != "failed" &&
      flight.status != "invalid") {
    return std::nullopt;
  }
  for (const nlohmann::json& m : j["metrics"]) {
    const std::optional<double> v = NumberFromJson(m);
    if (!v) return std::nullopt;
    flight.metrics.push_back(*v);
  }
  return flight;
}

SweepJournal::SweepJournal(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  fs::create_directories(fs::path(path_).parent_path(), ec);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd_ < 0) throw FileError(path_, std::strerror(errno));
  // Cut a torn last line (an interrupted write) so that the next record starts a new line.
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  if (size > 0) {
    off_t end = size;
    char c = 0;
    while (end > 0 && ::pread(fd_, &c, 1, end - 1) == 1 && c != '\n') --end;
    if (end != size && ::ftruncate(fd_, end) != 0) {
      const std::string reason = std::strerror(errno);
      ::close(fd_);
      throw FileError(path_, "cannot cut the torn last line: " + reason);
    }
  }
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void SweepJournal::Append(const SweepFlight& flight) {
  const std::string line = SweepFlightToJsonLine(flight) + "\n";
  size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path_, std::strerror(errno));
    }
    written += static_cast<size_t>(n);
  }
}

std::string SweepJournalDirectory(const std::string& directory) {
  return (fs::path(directory) / "journal").string();
}

std::string SweepJournalPath(const std::string& directory, int rank) {
  return (fs::path(SweepJournalDirectory(directory)) / ("rank-" + std::to_string(rank) + ".jsonl"))
      .string();
}

std::vector<SweepFlight> ReadSweepJournal(const std::string& directory, const SweepConfig& config) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(SweepJournalDirectory(directory), ec)) {
    if (entry.path().extension() == ".jsonl") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::map<int, SweepFlight> flights;
  for (const std::string& file : files) {
    std::istringstream in(ReadFile(file));
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // no newline after it: torn by an interruption
      std::optional<SweepFlight> f = SweepFlightFromJsonLine(line, config.metrics.size());
      if (!f || f->index < 0 || f->index >= config.flights) continue;
      // A record flown with another seed belongs to another campaign: its metrics would be
      // reported under this one's parameters.
      if (f->seed != SweepFlightSeed(config.seed, f->index)) {
        throw ConfigError(file + ": flight " + std::to_string(f->index) + " was flown with seed " +
                          std::to_string(f->seed) + ", but this campaign gives it " +
                          std::to_string(SweepFlightSeed(config.seed, f->index)) +
                          "; the journal belongs to another campaign. Use another --out, or "
                          "--restart to discard it.");
      }
      flights.emplace(f->index, std::move(*f));
    }
  }
  std::vector<SweepFlight> out;
  for (auto& [index, f] : flights) out.push_back(std::move(f));
  return out;
}

void PrepareSweepDirectory(const std::string& directory, const SweepConfig& config, bool restart) {
  const std::string path = (fs::path(directory) / "campaign.json").string();
  std::error_code ec;
  if (restart) {
    // The old outputs go too: they would otherwise sit beside an unfinished new campaign.
    fs::remove_all(SweepJournalDirectory(directory), ec);
    fs::remove_all(fs::path(directory) / "plots", ec);
    for (const char* f : {"flights.csv", "summary.json", "summary.md"}) {
      fs::remove(fs::path(directory) / f, ec);
    }
  } else if (!fs::exists(path, ec) && !ReadSweepJournal(directory, config).empty()) {
    // Without campaign.json nothing says which campaign the journal's flights belong to.
    throw ConfigError(SweepJournalDirectory(directory) +
                      ": a journal of flights without its campaign.json; resuming could mix two "
                      "campaigns. Use another --out, or --restart to discard the journal.");
  } else if (fs::exists(path, ec)) {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(path), nullptr, false);
    const std::string hash = j.is_object() && j.contains("hash") && j["hash"].is_string()
                                 ? j["hash"].get<std::string>()
                                 : "";
    if (hash != config.hash) {
      const size_t done = ReadSweepJournal(directory, config).size();
      throw ConfigError(path +
                        ": this directory holds a campaign started from a different "
                        "sweep or scenario file (hash " +
                        (hash.empty() ? "unreadable" : hash) + ", now " + config.hash +
                        "); resuming would mix the two. Use another "
                        "--out, or --restart to discard its journal" +
                        (done > 0 ? " (" + std::to_string(done) + " flights)" : "") + ".");
    }
  }
  nlohmann::json j;
  j["format"] = "slung sweep campaign 1";
  j["hash"] = config.hash;
  j["flights"] = config.flights;
  j["sweep"] = fs::path(config.source).filename().string();
  j["scenario"] = fs::path(config.scenario_path).filename().string();
  WriteJson(path, j);
}

}  // namespace slung
