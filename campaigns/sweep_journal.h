#pragma once

#include <optional>
#include <string>
#include <vector>

#include "campaigns/sweep_campaign.h"
#include "config/sweep_config.h"

namespace slung {

/// One journal line of a finished flight (no trailing newline): a JSON object with the index,
/// seed, status, reason and metrics, numbers printed so that they parse back to the same
/// doubles (non-finite values as the strings "nan", "inf", "-inf").
std::string SweepFlightToJsonLine(const SweepFlight& flight);
/// The flight of a journal line, or nullopt if the line is not a complete record with
/// `metric_count` metrics (e.g. torn by an interruption).
std::optional<SweepFlight> SweepFlightFromJsonLine(const std::string& line, size_t metric_count);

/// Appends finished flights to one journal file, one line per flight, each written with a
/// single write(2) to a file opened with O_APPEND: a killed process leaves whole lines and at
/// most one torn last line. Durable against the process dying, not against a power cut
/// (no fsync: a lost flight is simply flown again).
class SweepJournal {
 public:
  /// Opens `path` (creating it and its directory); a torn last line is cut off first, so the
  /// next record starts on a line of its own. Throws FileError naming the path.
  explicit SweepJournal(std::string path);
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  /// Not thread-safe: callers serialise (FlySweepFlights' callback is).
  void Append(const SweepFlight& flight);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

/// DIR/journal: one file per process (rank-R.jsonl), so MPI ranks never share a file.
std::string SweepJournalDirectory(const std::string& directory);
std::string SweepJournalPath(const std::string& directory, int rank);

/// Every finished flight recorded under DIR/journal (all *.jsonl files, in name order; the
/// first record of an index wins), sorted by index. Lines that do not parse, indices outside
/// the campaign and records with another metric count are ignored.
std::vector<SweepFlight> ReadSweepJournal(const std::string& directory, const SweepConfig& config);

/// Starts or resumes the campaign in `directory`: if DIR/campaign.json exists its hash must
/// equal config.hash, else ConfigError explains (another sweep or scenario file) and suggests
/// --restart; with `restart` the journal and the outputs of the old campaign are deleted first.
/// Writes DIR/campaign.json atomically.
void PrepareSweepDirectory(const std::string& directory, const SweepConfig& config, bool restart);

}  // namespace slung
