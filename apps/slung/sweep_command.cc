// `slung sweep SWEEP.yaml --out DIR`: Monte Carlo and grid campaigns of flights, on threads and
// (when launched by mpirun) MPI ranks, resumable from a journal (docs/sweeps.md).
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#ifdef SLUNG_WITH_MPI
#include <mpi.h>
#endif

#include "apps/slung/cli_common.h"
#include "apps/slung/commands.h"
#include "apps/slung/full_process.h"
#include "campaigns/sweep_campaign.h"
#include "campaigns/sweep_journal.h"
#include "common/atomic_file.h"
#include "common/parallel_for.h"
#include "common/staged_output.h"
#include "config/config_error.h"
#include "config/scenario_overlay.h"
#include "config/sweep_config.h"
#include "reports/sweep_report.h"

namespace slung::cli {
namespace {

constexpr int kInterrupted = 130;  // the shell's code for SIGINT

std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }

// The processes of this run: one, or the MPI world when launched by mpirun.
class World {
 public:
  World() {
#ifdef SLUNG_WITH_MPI
    // Only under a launcher: a plain run never initialises MPI (no singleton start-up cost).
    if (LaunchedByMpiLauncher()) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      mpi_ = true;
      // A stub MPI_Comm_rank (MUMPS's libmpiseq, pulled in by Ipopt, if it were bound first)
      // answers 0 on every rank: every rank would then fly and write as rank 0.
      const char* launcher_rank = std::getenv("OMPI_COMM_WORLD_RANK");
      if (launcher_rank != nullptr && std::atoi(launcher_rank) != rank_) {
        std::fprintf(stderr,
                     "slung: internal error: MPI_Comm_rank says rank %d but mpirun started "
                     "this process as rank %s: the MPI functions are bound to a stub library; "
                     "libmpi must precede Ipopt/MUMPS in the link\n",
                     rank_, launcher_rank);
        std::exit(1);
      }
    }
#endif
  }
  ~World() {
#ifdef SLUNG_WITH_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool mpi() const { return mpi_; }

  // Rank 0's `text` on every rank.
  std::string Broadcast(std::string text) const {
#ifdef SLUNG_WITH_MPI
    if (!mpi_) return text;
    unsigned long long n = text.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    text.resize(n);
    if (n > 0) MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
#endif
    return text;
  }

  // Every rank's `text`, concatenated in rank order, on rank 0 (empty elsewhere).
  std::string Gather(const std::string& text) const {
#ifdef SLUNG_WITH_MPI
    if (!mpi_) return text;
    int n = static_cast<int>(text.size());
    std::vector<int> sizes(size_), offsets(size_, 0);
    MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      long long total = 0;
      for (int r = 0; r < size_; ++r) {
        offsets[r] = static_cast<int>(total);
        total += sizes[r];
      }
      all.resize(static_cast<size_t>(total));
    }
    MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    return all;
#else
    return text;
#endif
  }

  // Ends every rank: an error on one rank must not leave the others waiting in a collective.
  [[noreturn]] void Abort(int code) const {
#ifdef SLUNG_WITH_MPI
    if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
  }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool mpi_ = false;
};

// The sweep file with `--set` arguments added to its overrides (after the file's own, so they
// win) and to its hash, so that a journal written without them is not resumed with them.
SweepConfig WithSets(SweepConfig config, const std::vector<std::string>& sets) {
  if (sets.empty()) return config;
  std::uint64_t hash = std::stoull(config.hash, nullptr, 16);
  for (const auto& [key, value] : ParseSetArguments(sets)) {
    if (key == "seed") throw ConfigError("--set seed: flights are seeded from the sweep's seed");
    for (const SweepParameter& p : config.parameters) {
      if (p.key == key)
        throw ConfigError("--set " + key + ": is a swept parameter of " + config.source);
    }
    config.overrides.emplace_back(key, value);
    hash = Fnv1a64("--set " + key + "=" + value, hash);
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(hash));
  config.hash = hex;
  return config;
}

// A progress bar on a terminal, else a line every tenth of the campaign or 10 s.
class Progress {
 public:
  Progress(int total, int already, std::string label, bool quiet)
      : total_(total),
        already_(already),
        label_(std::move(label)),
        quiet_(quiet),
        tty_(::isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}

  void Update(int done) {
    if (quiet_ || total_ == 0) return;
    const auto now = std::chrono::steady_clock::now();
    const double since_last = std::chrono::duration<double>(now - last_).count();
    const bool finished = done == total_;
    if (tty_) {
      if (!finished && since_last < 0.1) return;
    } else {
      const int step = std::max(1, total_ / 10);
      if (!finished && done % step != 0 && since_last < 10.0) return;
    }
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    char line[256];
    if (tty_) {
      constexpr int kWidth = 30;
      const int fill = static_cast<int>(static_cast<double>(kWidth) * done / total_);
      std::string bar(static_cast<size_t>(fill), '=');
      if (fill < kWidth) bar += '>' + std::string(static_cast<size_t>(kWidth - fill - 1), ' ');
      std::snprintf(line, sizeof(line), "\r%s[%s] %d/%d  %3.0f %%  %.1f flights/s  ETA %.0f s ",
                    label_.c_str(), bar.c_str(), done + already_, total_ + already_,
                    100.0 * done / total_, rate, eta);
      std::fputs(line, stderr);
      if (finished) std::fputc('\n', stderr);
    } else {
      std::snprintf(line, sizeof(line), "%s%d/%d flights (%.0f %%), %.1f flights/s, ETA %.0f s\n",
                    label_.c_str(), done + already_, total_ + already_, 100.0 * done / total_, rate,
                    eta);
      std::fputs(line, stderr);
    }
    std::fflush(stderr);
  }

 private:
  int total_, already_;
  std::string label_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace

CommandRunner AddSweepCommand(CLI::App& app, CommandParts parts) {
  struct Options {
    std::string sweep;
    std::string out;
    int jobs = 0;
    int limit = 0;
    int max_flights = 100000;
    bool restart = false;
    bool no_plots = false;
    bool quiet = false;
    std::vector<std::string> sets;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Fly a Monte Carlo or grid campaign over scenario parameters (SWEEP.yaml, "
      "docs/sweeps.md) and write DIR/flights.csv (one row per flight: parameters, metrics, "
      "status), DIR/summary.json and DIR/summary.md (mean, std, percentiles, failure rate) and "
      "DIR/plots/*.png. Flights are seeded from the campaign seed and their index, so results "
      "do not depend on --jobs or MPI ranks. Finished flights are journaled in DIR/journal: "
      "rerunning an interrupted campaign flies only the rest. Under `mpirun -n K` the flights "
      "are split across the K ranks and rank 0 writes the same files.");
  if (parts == CommandParts::kSummary) return nullptr;
  cmd->add_option("sweep", options->sweep, "Campaign file (YAML)")->required();
  cmd->add_option("--out,-o", options->out, "Output directory (created if missing)")->required();
  cmd->add_option("--jobs,-j", options->jobs,
                  "Flights in parallel per process; 0: one per CPU core (under mpirun: cores / "
                  "ranks on the node). The results do not depend on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--limit", options->limit,
                  "Fly at most N of the unfinished flights (per process), then stop as if "
                  "interrupted; 0: no limit")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-flights", options->max_flights,
                  "Refuse a campaign of more flights than this (each keeps ~1 kB in memory, the "
                  "journal and flights.csv); raise it explicitly for a bigger campaign")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--restart", options->restart,
                "Discard the journal in DIR (e.g. after changing the sweep file) and start over");
  cmd->add_flag("--no-plots", options->no_plots, "Do not render the PNG plots");
  cmd->add_flag(
      "--quiet,-q", options->quiet,
      "No progress bar and no file list: print only errors, the line of flights flown and the "
      "outcome (ok, threshold, failed, invalid)");
  AddSetOption(cmd, &options->sets);
  cmd->footer("Example:\n  slung sweep examples/sweeps/p2p-mass-grid.yaml --out out/sweep");
  return [options]() -> int {
    // Validate everything before any process writes anything (all ranks read the same files,
    // so they all stop here alike on bad input).
    const SweepCampaign campaign(WithSets(LoadSweepConfig(options->sweep), options->sets));
    if (campaign.flight_count() > options->max_flights) {
      throw BadInput{options->sweep + ": " + std::to_string(campaign.flight_count()) +
                     " flights, more than --max-flights " + std::to_string(options->max_flights) +
                     "; raise --max-flights to fly it"};
    }
    World world;
    const bool leader = world.rank() == 0;
    std::string error;
    std::string finished_lines;
    if (leader) {
      try {
        { const StagedOutput check(options->out); }  // the path is usable (length, type)
        PrepareOutputDirectory(options->out);
        PrepareSweepDirectory(options->out, campaign.config(), options->restart);
        for (const SweepFlight& f : ReadSweepJournal(options->out, campaign.config())) {
          finished_lines += SweepFlightToJsonLine(f) + "\n";
        }
      } catch (const BadInput& e) {
        error = e.message;
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    error = world.Broadcast(error);
    if (!error.empty()) {
      if (leader) std::fprintf(stderr, "slung: error: %s\n", error.c_str());
      return kBadInput;
    }
    finished_lines = world.Broadcast(finished_lines);
    const size_t metric_count = campaign.config().metrics.size();
    std::vector<SweepFlight> resumed;
    std::vector<char> finished(static_cast<size_t>(campaign.flight_count()), 0);
    {
      size_t start = 0;
      while (start < finished_lines.size()) {
        const size_t end = finished_lines.find('\n', start);
        std::optional<SweepFlight> f =
            SweepFlightFromJsonLine(finished_lines.substr(start, end - start), metric_count);
        if (f) {
          finished[static_cast<size_t>(f->index)] = 1;
          resumed.push_back(std::move(*f));
        }
        start = end + 1;
      }
    }
    // Flight i belongs to rank i mod K: a fixed split, so no rank waits for another's work.
    std::vector<int> todo;
    int unfinished = 0;
    for (int i = 0; i < campaign.flight_count(); ++i) {
      if (finished[static_cast<size_t>(i)]) continue;
      ++unfinished;
      if (i % world.size() == world.rank()) todo.push_back(i);
    }
    if (options->limit > 0 && static_cast<int>(todo.size()) > options->limit) {
      todo.resize(static_cast<size_t>(options->limit));
    }
    // Every flight allocates and frees a few MB of log buffers. By default glibc returns them
    // to the kernel (mmap threshold, heap trimming) and the next flight faults them in again:
    // measured here, a quarter of the CPU time of a campaign went to those page faults.
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    int jobs = options->jobs;
    if (jobs == 0) {
      jobs = ResolveJobs(0);
      if (const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE"); world.mpi() && local) {
        jobs = std::max(1, jobs / std::max(1, std::atoi(local)));
      }
    }
    std::string label = "sweep ";
    if (world.mpi()) label = "sweep rank 0 of " + std::to_string(world.size()) + " ";
    Progress progress(static_cast<int>(todo.size()),
                      world.mpi() ? 0 : campaign.flight_count() - unfinished, label,
                      options->quiet || !leader);
    const auto start = std::chrono::steady_clock::now();
    std::vector<SweepFlight> flown;
    std::string flown_lines;
    try {
      SweepJournal journal(SweepJournalPath(options->out, world.rank()));
      int done = 0;
      g_interrupted = false;
      auto previous = std::signal(SIGINT, OnInterrupt);
      flown = FlySweepFlights(
          campaign, todo, jobs,
          [&](const SweepFlight& f) {
            journal.Append(f);
            progress.Update(++done);
          },
          [] { return g_interrupted.load(); });
      std::signal(SIGINT, previous);
      for (const SweepFlight& f : flown) flown_lines += SweepFlightToJsonLine(f) + "\n";
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slung: error: rank %d: %s\n", world.rank(), e.what());
      if (world.mpi()) world.Abort(kInternalError);
      throw;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string all_flown = world.Gather(flown_lines);
    if (!leader) return g_interrupted ? kInterrupted : kOk;

    std::vector<SweepFlight> all = std::move(resumed);
    int flown_count = 0;
    {
      size_t pos = 0;
      while (pos < all_flown.size()) {
        const size_t end = all_flown.find('\n', pos);
        std::optional<SweepFlight> f =
            SweepFlightFromJsonLine(all_flown.substr(pos, end - pos), metric_count);
        if (f) {
          all.push_back(std::move(*f));
          ++flown_count;
        }
        pos = end + 1;
      }
    }
    const int resumed_count = static_cast<int>(all.size()) - flown_count;
    std::printf("flew %d flights (%d resumed from the journal) in %.2f s wall on %d thread%s%s",
                flown_count, resumed_count, wall, jobs, jobs == 1 ? "" : "s",
                world.mpi() ? (" x " + std::to_string(world.size()) + " ranks").c_str() : "");
    if (flown_count > 0 && wall > 0) std::printf(": %.1f flights/s", flown_count / wall);
    std::printf("\n");
    if (static_cast<int>(all.size()) < campaign.flight_count()) {
      std::printf(
          "%zu of %d flights finished (journal: %s); run the same command again to "
          "fly the rest\n",
          all.size(), campaign.flight_count(), SweepJournalDirectory(options->out).c_str());
      return g_interrupted ? kInterrupted : kOk;
    }
    // The journal stays in DIR; the results are staged and moved in together.
    StagedOutput output(options->out);
    const SweepOutputFiles files =
        WriteSweepOutputs(campaign, std::move(all), output.staging(), !options->no_plots);
    if (files.plots_skipped && !options->no_plots) {
      std::fprintf(stderr, "slung: warning: %s\n", files.plots_note.c_str());
    }
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(files.summary_json));
    output.Commit();
    const nlohmann::json& counts = summary["counts"];
    std::printf("%d ok, %d threshold, %d failed, %d invalid", counts["ok"].get<int>(),
                counts["threshold"].get<int>(), counts["failed"].get<int>(),
                counts["invalid"].get<int>());
    if (summary["failure_rate"].is_number()) {
      std::printf("; failure rate %.2f %%", 100.0 * summary["failure_rate"].get<double>());
    }
    std::printf("\n");
    if (!options->quiet) {
      std::printf("%s\n%s\n", output.Final(files.csv).c_str(),
                  output.Final(files.summary_md).c_str());
    }
    return kOk;
  };
}

}  // namespace slung::cli
