// The simulator's budget: the appendix A mission length (24 000 s) flown as the lawnmower
// baseline over the synthetic basin at >= 50 000 x real time on one core (<= 0.48 s),
// with the cost per part of the step.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "afm/mission/Mission.hpp"
#include "afm/sim/Simulation.hpp"
#include "afm/sweep/SimulateRun.hpp"
#include "afm/terrain/Import.hpp"

namespace {

const afm::terrain::TinTerrain& basin() {
  static const afm::terrain::TinTerrain t = [] {
    afm::terrain::ImportOptions o;
    o.inputs = {std::string(AFM_SOURCE_DIR) + "/data/synthetic/charles_basin.xyz"};
    return afm::terrain::TinTerrain(afm::terrain::importTin(o).tin);
  }();
  return t;
}

const afm::mission::Mission& baseline() {
  static const afm::mission::Mission m =
      afm::mission::loadMission(std::string(AFM_SOURCE_DIR) + "/examples/lawnmower_baseline.msn");
  return m;
}

void BM_SimulateLawnmower24000s(benchmark::State& state) {
  const auto& terrain = basin();
  const auto& mission = baseline();
  for (auto _ : state) {
    auto run = afm::sim::simulate(mission, terrain, 1);
    benchmark::DoNotOptimize(run.track.data());
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(24000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateLawnmower24000s)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same run with each part of the step timed (the clocks add a little overhead).
void BM_SimulateLawnmowerBreakdown(benchmark::State& state) {
  const auto& terrain = basin();
  const auto& mission = baseline();
  afm::sim::StepTimings sum;
  for (auto _ : state) {
    afm::sim::StepTimings t;
    auto run = afm::sim::simulate(mission, terrain, 1, {}, &t);
    benchmark::DoNotOptimize(run.track.data());
    sum.dynamics += t.dynamics;
    sum.altimeter += t.altimeter;
    sum.navigation += t.navigation;
    sum.behaviors += t.behaviors;
    sum.recording += t.recording;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["dynamics_ms"] = 1e3 * sum.dynamics / n;
  state.counters["altimeter_ms"] = 1e3 * sum.altimeter / n;
  state.counters["navigation_ms"] = 1e3 * sum.navigation / n;
  state.counters["behaviors_ms"] = 1e3 * sum.behaviors / n;
  state.counters["recording_ms"] = 1e3 * sum.recording / n;
}
BENCHMARK(BM_SimulateLawnmowerBreakdown)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The appendix A mission as printed, trench_finder included (issue budget: >= 50 000 x real time).
void BM_SimulateTrenchFinderAppendixA(benchmark::State& state) {
  const auto& terrain = basin();
  static const afm::mission::Mission m =
      afm::mission::loadMission(std::string(AFM_SOURCE_DIR) + "/examples/thesis_appendix_a.msn");
  for (auto _ : state) {
    auto run = afm::sim::simulate(m, terrain, 1);
    benchmark::DoNotOptimize(run.track.data());
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(24000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateTrenchFinderAppendixA)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same run with the sweep's recorder: only the metrics kept, the passive map judged.
void BM_SimulateLawnmowerMetricsOnly(benchmark::State& state) {
  const auto& terrain = basin();
  const auto& mission = baseline();
  for (auto _ : state) {
    auto metrics = afm::sweep::simulateMetrics(mission, terrain, 1);
    benchmark::DoNotOptimize(metrics);
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(24000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateLawnmowerMetricsOnly)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same run streamed to a run directory, as afm simulate writes it.
void BM_SimulateLawnmowerToDirectory(benchmark::State& state) {
  const auto& terrain = basin();
  const auto& mission = baseline();
  const auto dir = std::filesystem::temp_directory_path() / "afm-bench-run";
  afm::sweep::RunInputs in;
  in.seed = 1;
  for (auto _ : state) {
    auto summary = afm::sweep::simulateToDirectory(dir, mission, terrain, in);
    benchmark::DoNotOptimize(summary);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SimulateLawnmowerToDirectory)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
