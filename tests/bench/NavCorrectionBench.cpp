// Navigation-bias estimation on the thesis' mission length: 8 h 20 min of dead reckoning at
// 10 Hz (300 000 samples) over a lawnmower with cross lines, GPS fixes at launch, every 2 h and
// at recovery; the thesis' combined bias (heading −1.1°, speed +5 cm/s, current 0.4 cm/s N,
// 1.1 cm/s E).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "afm/analysis/NavCorrection.hpp"

namespace {

using afm::Point2;
using afm::analysis::AbsoluteFix;
using afm::analysis::NavigationLog;

constexpr double kDt = 0.1;
constexpr double kEnd = 30000;

struct Data {
  NavigationLog log;
  std::vector<AbsoluteFix> fixes;
  std::vector<double> times;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    out.log.start = {0, 0};
    struct Leg {
      double deg, s;
    };
    std::vector<Leg> legs;
    for (int i = 0; i < 5; ++i) legs.insert(legs.end(), {{0, 1500}, {90, 100}, {180, 1500}, {90, 100}});
    for (int i = 0; i < 6; ++i) legs.insert(legs.end(), {{0, 150}, {270, 1000}, {0, 150}, {90, 1000}});
    legs.push_back({180, 1e9});
    const double bias = -1.1 * std::numbers::pi / 180, offset = 0.05, cn = 0.004, ce = 0.011;
    Point2 truth;
    double next = 0;
    std::size_t leg = 0;
    double legEnd = legs[0].s;
    const auto n = static_cast<std::size_t>(std::llround(kEnd / kDt));
    for (std::size_t i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) * kDt;
      if (t >= legEnd && leg + 1 < legs.size()) legEnd += legs[++leg].s;
      const double psi = legs[leg].deg * std::numbers::pi / 180;
      out.log.samples.push_back({t, psi, 1.0});
      out.times.push_back(t);
      if (t >= next - 1e-9 || i == n) {
        out.fixes.push_back({t, truth, 3.0, "gps"});
        next += 7200;
      }
      truth.north += ((1.0 + offset) * std::cos(psi + bias) + cn) * kDt;
      truth.east += ((1.0 + offset) * std::sin(psi + bias) + ce) * kDt;
    }
    return out;
  }();
  return d;
}

// The whole estimate: the cumulative integrals, the robust solve, the observability check with
// its re-solve, and the covariance.
void BM_EstimateNavBias_8h20m_10Hz(benchmark::State& state) {
  const auto& d = data();
  for (auto _ : state) {
    auto r = afm::analysis::estimateNavBias(d.log, d.fixes, {});
    benchmark::DoNotOptimize(r.bias.headingBiasRad);
  }
  state.counters["samples"] = static_cast<double>(d.log.samples.size());
}
BENCHMARK(BM_EstimateNavBias_8h20m_10Hz)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Re-integrating the corrected track at every sample (what moving pings and edgels costs).
void BM_CorrectedTrackAtEverySample(benchmark::State& state) {
  const auto& d = data();
  const auto r = afm::analysis::estimateNavBias(d.log, d.fixes, {});
  for (auto _ : state) {
    const auto track = afm::analysis::correctedTrack(d.log, r.bias);
    auto p = track->at(d.times);
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_CorrectedTrackAtEverySample)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The linear method over the same log, applied at every sample.
void BM_LinearCorrectionAtEverySample(benchmark::State& state) {
  const auto& d = data();
  for (auto _ : state) {
    const auto track = afm::analysis::linearCorrection(d.log, d.fixes);
    auto p = track->at(d.times);
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_LinearCorrectionAtEverySample)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
