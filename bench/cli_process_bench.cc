// The slung program as a user runs it, one whole process per iteration: `slung --help`
// (start-up alone, beside /bin/true's), `slung simulate` of the 1-kg helix for 20, 200 and 2,000
// simulated seconds (reading, flying, writing trajectory.csv and summary.json; the 20-s flight
// also into a new directory each time, without replacing a previous run's files), and the sweep's
// cost per flight on examples/sweeps/p2p-monte-carlo.yaml with one thread. Each simulate row also
// reports `vs_integration`: its wall time over that of the same flight integrated in this process
// without a log (the BM_HelixFlightDiagram work of helix_flight_bench), measured in the same
// run, and the process's peak resident memory; `cpu_vs_integration` is the same ratio in CPU
// time (user + system of the process, the flight's own CPU time), steadier on a busy machine.
// BM_SimulateParts splits a simulate into its two halves in this process, in CPU time: the
// flight with its 100-Hz log of every trajectory.csv channel, and writing that log as
// trajectory.csv (formatting and the file), each over the integration alone.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/time_series_csv.h"
#include "closed_loop/closed_loop.h"
#include "closed_loop/scenario_runner.h"
#include "config/scenario.h"
#include "slung_source_paths.h"
#include "systems/simulation/simulator.h"

extern char** environ;

namespace slung {
namespace {

const std::string kSource = SLUNG_SOURCE_DIR;
const std::string kHelix = kSource + "/examples/scenarios/paper-helix-1kg.yaml";

struct ProcessRun {
  double wall = 0.0;      // s
  double cpu = 0.0;       // s, user + system: what the ratios use on a shared machine
  double peak_rss = 0.0;  // MB
};

double Seconds(const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; }

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Runs `args` (args[0] the program) with stdout and stderr discarded; throws unless it exits 0.
ProcessRun Run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw std::runtime_error("cannot run " + args[0]);
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  ProcessRun r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu = Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
  r.peak_rss = usage.ru_maxrss / 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(args[0] + (args.size() > 1 ? " " + args[1] : "") + " failed");
  }
  return r;
}

std::string ScratchDirectory(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("slung-bench-" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

struct Integration {
  double wall = 0.0;  // s
  double cpu = 0.0;   // s
};

// Time to integrate the helix for `duration` in this process, no log (median of 3).
Integration IntegrationTime(double duration) {
  static std::map<double, Integration> cache;
  if (auto it = cache.find(duration); it != cache.end()) return it->second;
  Scenario s = LoadScenario(kHelix);
  s.duration = duration;
  const ClosedLoop loop = BuildClosedLoop(s, /*log=*/false);
  std::vector<double> walls, cpus;
  for (int i = 0; i < 3; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ProcessCpuSeconds();
    Simulator sim(*loop.diagram, nullptr, s.integrator);
    sim.AdvanceTo(s.duration);
    cpus.push_back(ProcessCpuSeconds() - cpu_start);
    walls.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(walls.begin(), walls.end());
  std::sort(cpus.begin(), cpus.end());
  return cache[duration] = {walls[1], cpus[1]};
}

void Report(benchmark::State& state, const std::vector<ProcessRun>& runs) {
  double wall = 0.0, cpu = 0.0, rss = 0.0;
  for (const ProcessRun& r : runs) {
    wall += r.wall;
    cpu += r.cpu;
    rss = std::max(rss, r.peak_rss);
  }
  state.counters["wall_ms"] = 1e3 * wall / runs.size();
  state.counters["cpu_ms"] = 1e3 * cpu / runs.size();
  state.counters["peak_rss_MB"] = rss;
}

// Beside each `slung --help`, /bin/true: the cost of starting and ending any process on this
// machine (exec, loader, exit), which no change to slung can remove.
void BM_SlungHelp(benchmark::State& state) {
  std::vector<ProcessRun> runs;
  double bare_wall = 0.0;
  for (auto _ : state) {
    bare_wall += Run({"/bin/true"}).wall;
    runs.push_back(Run({SLUNG_CLI, "--help"}));
    state.SetIterationTime(runs.back().wall);
  }
  Report(state, runs);
  state.counters["bare_process_ms"] = 1e3 * bare_wall / runs.size();
}

// With `fresh_out` each run writes into a new directory, as a user's first run does; otherwise
// every run after the first replaces the previous run's files, as a rerun does (the kernel then
// frees the old files' pages inside the process's time).
void BM_SlungSimulateHelix(benchmark::State& state, double duration, bool fresh_out) {
  const Integration integration = IntegrationTime(duration);
  const std::string out = ScratchDirectory("simulate");
  std::vector<ProcessRun> runs;
  for (auto _ : state) {
    if (fresh_out) std::filesystem::remove_all(out);  // outside the process's time
    runs.push_back(
        Run({SLUNG_CLI, "simulate", kHelix, "--quiet", "--set",
             "simulation.duration=" + std::to_string(static_cast<int>(duration)), "--out", out}));
    state.SetIterationTime(runs.back().wall);
  }
  Report(state, runs);
  state.counters["integration_ms"] = 1e3 * integration.wall;
  state.counters["vs_integration"] = state.counters["wall_ms"] / (1e3 * integration.wall);
  // The same ratio in CPU time, which other work on a shared machine does not inflate.
  state.counters["cpu_vs_integration"] = state.counters["cpu_ms"] / (1e3 * integration.cpu);
  std::filesystem::remove_all(out);
}

void BM_SimulateParts(benchmark::State& state, double duration) {
  const Integration integration = IntegrationTime(duration);
  Scenario s = LoadScenario(kHelix);
  s.duration = duration;
  const std::string out = ScratchDirectory("parts");
  std::filesystem::create_directories(out);
  const std::string csv = out + "/trajectory.csv";
  double flight_cpu = 0.0, format_cpu = 0.0;
  for (auto _ : state) {
    const double t0 = ProcessCpuSeconds();
    const FlightResult result = RunScenario(s, FlightLog::kFull);
    const double t1 = ProcessCpuSeconds();
    WriteCsv(csv, result.log);  // as `slung simulate` writes it: one reused buffer, staged file
    const double t2 = ProcessCpuSeconds();
    flight_cpu += t1 - t0;
    format_cpu += t2 - t1;
    state.SetIterationTime(t2 - t0);
  }
  const double bytes = static_cast<double>(std::filesystem::file_size(csv));
  std::filesystem::remove_all(out);
  const double n = static_cast<double>(state.iterations());
  state.counters["integration_ms"] = 1e3 * integration.cpu;
  state.counters["logged_flight_ms"] = 1e3 * flight_cpu / n;
  state.counters["write_csv_ms"] = 1e3 * format_cpu / n;
  state.counters["logged_vs_integration"] = flight_cpu / n / integration.cpu;
  state.counters["write_csv_vs_integration"] = format_cpu / n / integration.cpu;
  state.counters["csv_MB"] = bytes / 1e6;
}

void BM_SweepPerFlight(benchmark::State& state) {
  constexpr int kFlights = 1000;  // examples/sweeps/p2p-monte-carlo.yaml
  std::vector<ProcessRun> runs;
  for (auto _ : state) {
    const std::string out = ScratchDirectory("sweep");  // empty: no journal to resume from
    runs.push_back(Run({SLUNG_CLI, "sweep", kSource + "/examples/sweeps/p2p-monte-carlo.yaml",
                        "--jobs", "1", "--no-plots", "--quiet", "--out", out}));
    state.SetIterationTime(runs.back().wall);
    std::filesystem::remove_all(out);
  }
  Report(state, runs);
  state.counters["ms_per_flight"] = state.counters["wall_ms"] / kFlights;
  state.counters["flights_per_s"] = 1e3 / state.counters["ms_per_flight"];
}

BENCHMARK(BM_SlungHelp)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(100);
BENCHMARK_CAPTURE(BM_SlungSimulateHelix, 20s, 20.0, false)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(BM_SlungSimulateHelix, 20s_fresh_out, 20.0, true)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(BM_SlungSimulateHelix, 200s, 200.0, false)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_SlungSimulateHelix, 2000s, 2000.0, false)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_SimulateParts, 20s, 20.0)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK_CAPTURE(BM_SimulateParts, 200s, 200.0)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_SimulateParts, 2000s, 2000.0)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_SweepPerFlight)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace slung
