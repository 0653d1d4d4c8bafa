// afm sweep's budget: 1 000 eight-hour trench_finder missions on 2 cores in at most 3 minutes,
// metrics and the zone completeness included. Each benchmark flies a sweep of N runs (the
// appendix A mission over the synthetic basin, 28 800 s, seeds 1 … N) with 1 or 2 workers,
// from the sweep file to runs.csv and summary.csv, and reports the wall time per run
// (`wall_s_per_run`), the CPU time per run (`cpu_s_per_run`, all threads) and the wall time
// 1 000 such runs would take (`s_per_1000_runs`).
//
//   afm_sweep_bench --benchmark_filter='BM_Sweep/40/'     N = 40 runs, 1 and 2 workers
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "afm/sweep/Sweep.hpp"
#include "afm/terrain/Import.hpp"
#include "afm/terrain/TinFile.hpp"

namespace {

namespace fs = std::filesystem;

double cpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

//! A folder with the basin's TIN, the appendix A mission and a sweep file of `runs` runs.
fs::path study(std::size_t runs) {
  const fs::path dir = fs::temp_directory_path() / ("afm-sweep-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  if (!fs::exists(dir / "basin.afmtin")) {
    afm::terrain::ImportOptions o;
    o.inputs = {std::string(AFM_SOURCE_DIR) + "/data/synthetic/charles_basin.xyz"};
    afm::terrain::writeTin(dir / "basin.afmtin", afm::terrain::importTin(o).tin);
    fs::copy_file(std::string(AFM_SOURCE_DIR) + "/examples/thesis_appendix_a.msn", dir / "a.msn",
                  fs::copy_options::overwrite_existing);
  }
  std::ofstream(dir / "s.sweep") << "case: basin a.msn basin.afmtin\naxis: mission_timer.time(s) 28800\n"
                                    "axis: setpoint.time(s) 28800\nseeds: "
                                 << runs << "\n";
  return dir;
}

void BM_Sweep(benchmark::State& state) {
  const auto runs = static_cast<std::size_t>(state.range(0));
  const auto jobs = static_cast<unsigned>(state.range(1));
  const fs::path dir = study(runs);
  const auto file = afm::sweep::loadSweepFile(dir / "s.sweep");
  double wall = 0, cpu = 0;
  for (auto _ : state) {
    fs::remove_all(dir / "out");
    afm::sweep::SweepOptions o;
    o.outDir = dir / "out";
    o.jobs = jobs;
    const double c0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = afm::sweep::runSweep(file, o);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += cpuSeconds() - c0;
    if (r.failed != 0 || r.computed != runs) state.SkipWithError("a run of the sweep failed");
  }
  fs::remove_all(dir);
  const double n = static_cast<double>(state.iterations()) * static_cast<double>(runs);
  state.counters["wall_s_per_run"] = wall / n;
  state.counters["cpu_s_per_run"] = cpu / n;
  state.counters["s_per_1000_runs"] = 1000 * wall / n;
}
BENCHMARK(BM_Sweep)
    ->ArgsProduct({{4, 40, 100}, {1, 2}})
    ->ArgNames({"runs", "jobs"})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
