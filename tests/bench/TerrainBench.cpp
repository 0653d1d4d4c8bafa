// Benchmarks of afm's terrain foundation against the budgets in docs/performance.md:
//
//   * import of 1 M XYZ points <= 1.5 x a bare CGAL range insert of the same points (same run);
//   * loading a 1 M-vertex .afmtin <= 0.3 s;
//   * isolines for 20 levels on a 2 M-triangle TIN <= 0.1 s.
//
// The data are made once per run: 1 M seeded soundings of a smooth basin, jittered about a 2 m
// grid over a 2 km square in UTM 19N, written as XYZ text into a temporary folder (or into
// $AFM_BENCH_DIR, which is then kept), and once more in WGS 84 longitude and latitude. Further
// benchmarks split the import into its parts, so that a regression can be traced to the text
// reader, the triangulation or the file.
//
// After the usual Google Benchmark output the program prints the budgets with the medians of
// the run. With AFM_BENCH_ENFORCE=1 it exits with status 1 when a budget is missed.
// AFM_BENCH_REPETITIONS sets the repetitions of each benchmark (default 5).
//
// Memory: on a virtual machine, handing fresh pages to a process (page faults) can cost as
// much as the arithmetic, and whether a benchmark iteration gets fresh or recycled pages
// depends on what ran before it. So the program fixes glibc's malloc policy:
//   AFM_BENCH_MEMORY=fresh (default): every large block comes fresh from the kernel, as it
//     does in a new `afm import` or `afm contour` process;
//   AFM_BENCH_MEMORY=reuse: freed memory is kept and reused, so only the computation is timed.

#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "BareCgal.hpp"
#include "afm/core/Random.hpp"
#include "afm/geo/Crs.hpp"
#include "afm/terrain/Import.hpp"
#include "afm/terrain/Isolines.hpp"
#include "afm/terrain/TinBuilder.hpp"
#include "afm/terrain/TinFile.hpp"

namespace fs = std::filesystem;
using afm::terrain::Tin;
using afm::terrain::Vertex;

namespace {

// ---------------------------------------------------------------------------------------------
// The malloc policy (see the top of the file).

std::string gMemoryMode = "fresh";

bool setMemoryMode() {
  if (const char* m = std::getenv("AFM_BENCH_MEMORY"); m != nullptr && *m != '\0') gMemoryMode = m;
#ifdef __GLIBC__
  if (gMemoryMode == "fresh") {
    // Fixed thresholds (no dynamic adjustment): blocks of 128 KiB and more are mapped afresh,
    // and free memory at the top of the heap is returned at once.
    return mallopt(M_MMAP_THRESHOLD, 128 * 1024) == 1 && mallopt(M_TRIM_THRESHOLD, 128 * 1024) == 1;
  }
  if (gMemoryMode == "reuse") {
    // Everything from the heap, and nothing given back.
    return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, -1) == 1;
  }
  return false;  // neither fresh nor reuse
#else
  return true;  // another C library: its own policy
#endif
}

// ---------------------------------------------------------------------------------------------
// The data set.

constexpr int kGrid = 1000;            // 1000 x 1000 = 1 M soundings
constexpr double kCellM = 2.0;         // 2 km square
constexpr double kJitterM = 0.9;       // each sounding within +-0.9 m of its cell centre
constexpr double kNoiseM = 0.03;       // sounding noise (1 sigma)
constexpr double kOriginX = 327600.0;  // UTM 19N, the south-west corner of afm synth's basin
constexpr double kOriginY = 4690400.0;
constexpr std::uint64_t kSeed = 20240601;
constexpr int kLevels = 20;

constexpr double kImportRatioBudget = 1.5;
constexpr double kReadTinBudgetMs = 300.0;
constexpr double kIsolinesBudgetMs = 100.0;

constexpr double kPi = 3.14159265358979323846;

//! A smooth basin: a gentle swell, a deep hole and a short ripple; about 4 to 14 m deep.
double surfaceDepth(double north, double east) {
  const double swell = 4.0 * std::sin(2.0 * kPi * east / 1300.0) * std::cos(2.0 * kPi * north / 1100.0);
  const double dn = north - 1250.0, de = east - 700.0;
  const double hole = 5.0 * std::exp(-(dn * dn + de * de) / (300.0 * 300.0));
  const double ripple = 0.25 * std::sin(2.0 * kPi * (east + 0.6 * north) / 90.0);
  return 8.0 + swell + hole + ripple;
}

void appendFixed2(std::string& s, double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  if (ec != std::errc()) throw std::runtime_error("cannot format a number");
  s.append(buf, ptr);
}

struct Data {
  fs::path dir;
  bool keepDir = false;
  fs::path xyz;            //!< the 1 M-point XYZ file
  fs::path xyzGeographic;  //!< the same points in longitude and latitude (WGS 84)
  fs::path tinPath;        //!< the 1 M-vertex .afmtin written from it
  afm::terrain::ImportOptions importOptions;
  std::vector<Vertex> local;  //!< the points exactly as the import hands them to the TIN builder
  std::unique_ptr<afm::bench::BareCgalPoints> cgal;
  Tin tin;                     //!< the imported TIN (1 M vertices, ~2 M triangles)
  std::vector<double> levels;  //!< 20 levels inside its depth range
};

Data* g = nullptr;

Data makeData() {
  Data d;
  if (const char* dir = std::getenv("AFM_BENCH_DIR"); dir != nullptr && *dir != '\0') {
    d.dir = dir;
    d.keepDir = true;
  } else {
    d.dir = fs::temp_directory_path() / ("afm-bench-" + std::to_string(::getpid()));
  }
  fs::create_directories(d.dir);
  d.xyz = d.dir / "bench-1m.xyz";
  d.tinPath = d.dir / "bench-1m.afmtin";

  // The XYZ text, as a survey export would give it: map coordinates and depths in centimetres.
  afm::RandomStream rng = afm::RandomStream::derive(kSeed, "bench.points");
  std::string text;
  text.reserve(static_cast<std::size_t>(kGrid) * kGrid * 33 + 256);
  text += "# afm benchmark: 1 M soundings of a smooth basin, jittered about a 2 m grid\n";
  text += "# crs: EPSG:32619\n";
  text += "# origin: 327600.00,4690400.00\n";
  text += "x,y,depth\n";
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const double north = (i + 0.5) * kCellM + rng.uniform(-kJitterM, kJitterM);
      const double east = (j + 0.5) * kCellM + rng.uniform(-kJitterM, kJitterM);
      const double depth = surfaceDepth(north, east) + rng.normal(0.0, kNoiseM);
      appendFixed2(text, kOriginX + east);
      text += ',';
      appendFixed2(text, kOriginY + north);
      text += ',';
      appendFixed2(text, depth);
      text += '\n';
    }
  }
  {
    std::ofstream f(d.xyz, std::ios::binary | std::ios::trunc);
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!f) throw std::runtime_error("cannot write " + d.xyz.string());
  }
  d.importOptions.inputs = {d.xyz.string()};

  // The points as afm reads them: parsed by afm's own reader and shifted to the local frame the
  // same way the import does (the file's CRS is the working CRS, so no reprojection).
  const auto raw = afm::terrain::readTextPoints(d.xyz.string(), d.importOptions);
  d.local.resize(raw.x.size());
  for (std::size_t k = 0; k < raw.x.size(); ++k) {
    d.local[k] = {raw.y[k] - kOriginY, raw.x[k] - kOriginX, raw.depth[k]};
  }
  d.cgal = std::make_unique<afm::bench::BareCgalPoints>(d.local);

  // The same soundings in longitude and latitude, as a GPS-logged survey gives them; importing
  // them reprojects every point into the UTM zone of the data.
  {
    std::vector<double> lon = raw.x, lat = raw.y;
    afm::geo::Transformer toLonLat(afm::geo::Crs::fromUserText("EPSG:32619", "the benchmark CRS"),
                                   afm::geo::Crs::fromUserText("EPSG:4326", "WGS 84"));
    toLonLat.transform(lon, lat, "the benchmark points");
    std::string geo;
    geo.reserve(lon.size() * 40 + 256);
    geo += "# afm benchmark: the same soundings in WGS 84 longitude and latitude\n";
    geo += "# crs: EPSG:4326\n";
    geo += "lon,lat,depth\n";
    char buf[64];
    for (std::size_t k = 0; k < lon.size(); ++k) {
      for (double v : {lon[k], lat[k]}) {
        auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 8);
        if (ec != std::errc()) throw std::runtime_error("cannot format a number");
        geo.append(buf, ptr);
        geo += ',';
      }
      appendFixed2(geo, raw.depth[k]);
      geo += '\n';
    }
    d.xyzGeographic = d.dir / "bench-1m-wgs84.xyz";
    std::ofstream f(d.xyzGeographic, std::ios::binary | std::ios::trunc);
    f.write(geo.data(), static_cast<std::streamsize>(geo.size()));
    if (!f) throw std::runtime_error("cannot write " + d.xyzGeographic.string());
  }

  // The TIN, through the whole import, written as `afm import` writes it.
  d.tin = afm::terrain::importTin(d.importOptions).tin;
  afm::terrain::writeTin(d.tinPath, d.tin);

  double lo = 1e300, hi = -1e300;
  for (const auto& v : d.tin.vertices) {
    lo = std::min(lo, v.depth);
    hi = std::max(hi, v.depth);
  }
  for (int k = 0; k < kLevels; ++k) d.levels.push_back(lo + (hi - lo) * (k + 1) / (kLevels + 1));
  d.levels = afm::terrain::contourLevels(d.tin, d.levels, std::nullopt);  // checks they lie inside

  std::fprintf(stderr,
               "afm bench data: %zu soundings in %s (%.1f MB); TIN of %zu vertices and %zu triangles in %s "
               "(%.1f MB); %zu levels from %.2f to %.2f m\n",
               d.local.size(), d.xyz.string().c_str(), static_cast<double>(fs::file_size(d.xyz)) / 1e6,
               d.tin.vertices.size(), d.tin.triangles.size(), d.tinPath.string().c_str(),
               static_cast<double>(fs::file_size(d.tinPath)) / 1e6, d.levels.size(), d.levels.front(), d.levels.back());
  return d;
}

// ---------------------------------------------------------------------------------------------
// The import against the bare CGAL insert. Both are timed by hand (UseManualTime), each
// iteration including the teardown of what it built, and the samples are kept for the ratio.

using Clock = std::chrono::steady_clock;
std::vector<double> gImportMs, gImportCpuMs;  // wall-clock and CPU time of each iteration
std::vector<double> gCgalMs, gCgalCpuMs;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

//! Minor page faults of the process so far: each is a fresh 4 KiB page handed over by the kernel.
double pageFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_minflt);
}

//! Reports the page faults per iteration since `start` as the counter "page_faults".
void countFaults(benchmark::State& state, double start) {
  state.counters["page_faults"] = benchmark::Counter(pageFaults() - start, benchmark::Counter::kAvgIterations);
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void BM_ImportXyz(benchmark::State& state) {
  std::size_t vertices = 0, triangles = 0;
  const double faults0 = pageFaults();
  for (auto _ : state) {
    const double c0 = threadCpuSeconds();
    const auto t0 = Clock::now();
    {
      afm::terrain::ImportResult r = afm::terrain::importTin(g->importOptions);
      benchmark::DoNotOptimize(r.tin.triangles.data());
      vertices = r.tin.vertices.size();
      triangles = r.tin.triangles.size();
    }
    const double s = seconds(t0, Clock::now());
    state.SetIterationTime(s);
    gImportMs.push_back(s * 1e3);
    gImportCpuMs.push_back((threadCpuSeconds() - c0) * 1e3);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g->local.size()));
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["triangles"] = static_cast<double>(triangles);
  countFaults(state, faults0);
}

void BM_ImportXyzGeographic(benchmark::State& state) {
  afm::terrain::ImportOptions options;
  options.inputs = {g->xyzGeographic.string()};
  std::size_t vertices = 0;
  const double faults0 = pageFaults();
  for (auto _ : state) {
    afm::terrain::ImportResult r = afm::terrain::importTin(options);
    benchmark::DoNotOptimize(r.tin.triangles.data());
    vertices = r.tin.vertices.size();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g->local.size()));
  state.counters["vertices"] = static_cast<double>(vertices);
  countFaults(state, faults0);
}

void BM_BareCgalInsert(benchmark::State& state) {
  std::size_t faces = 0;
  const double faults0 = pageFaults();
  for (auto _ : state) {
    const double c0 = threadCpuSeconds();
    const auto t0 = Clock::now();
    faces = g->cgal->triangulate();
    benchmark::DoNotOptimize(faces);
    const double s = seconds(t0, Clock::now());
    state.SetIterationTime(s);
    gCgalMs.push_back(s * 1e3);
    gCgalCpuMs.push_back((threadCpuSeconds() - c0) * 1e3);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g->cgal->size()));
  state.counters["faces"] = static_cast<double>(faces);  // with the infinite ones
  countFaults(state, faults0);
}

void BM_ImportOverCgal(benchmark::State& state) {
  if (gImportMs.empty() || gCgalMs.empty()) {
    state.SkipWithError("needs Import/Xyz1M and BareCgal/Insert1M in the same run (do not filter them out)");
    return;
  }
  const double importMs = median(gImportMs);
  const double cgalMs = median(gCgalMs);
  for (auto _ : state) benchmark::DoNotOptimize(importMs / cgalMs);
  state.counters["import_ms"] = importMs;
  state.counters["cgal_ms"] = cgalMs;
  state.counters["ratio"] = importMs / cgalMs;
  state.counters["ratio_cpu"] = median(gImportCpuMs) / median(gCgalCpuMs);
  state.counters["budget"] = kImportRatioBudget;
}

// ---------------------------------------------------------------------------------------------
// The parts of the import, and the TIN file.

void BM_ReadTextPoints(benchmark::State& state) {
  const double faults0 = pageFaults();
  for (auto _ : state) {
    auto raw = afm::terrain::readTextPoints(g->xyz.string(), g->importOptions);
    benchmark::DoNotOptimize(raw.x.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g->local.size()));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(fs::file_size(g->xyz)));
  countFaults(state, faults0);
}

void BM_Triangulate(benchmark::State& state) {
  const double faults0 = pageFaults();
  for (auto _ : state) {
    Tin tin = afm::terrain::triangulate(g->local, afm::terrain::DuplicateRule::Shoalest);
    benchmark::DoNotOptimize(tin.triangles.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g->local.size()));
  countFaults(state, faults0);
}

//! The same, with 10 soundings that repeat a position (overlapping lines, a chart sounding on a
//! contour): real surveys often have a few, and the merge must not cost a second triangulation.
void BM_TriangulateWithRepeats(benchmark::State& state) {
  std::vector<Vertex> points = g->local;
  for (std::size_t k = 0; k < 10; ++k) {
    Vertex v = g->local[k * (g->local.size() / 10)];
    v.depth += 0.1;
    points.push_back(v);
  }
  const double faults0 = pageFaults();
  afm::terrain::BuildStats stats;
  for (auto _ : state) {
    Tin tin = afm::terrain::triangulate(points, afm::terrain::DuplicateRule::Shoalest, &stats);
    benchmark::DoNotOptimize(tin.triangles.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
  state.counters["merged"] = static_cast<double>(stats.mergedDuplicates);
  countFaults(state, faults0);
}

void BM_WriteTin(benchmark::State& state) {
  const fs::path out = g->dir / "bench-1m-write.afmtin";
  const double faults0 = pageFaults();
  for (auto _ : state) afm::terrain::writeTin(out, g->tin);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(fs::file_size(out)));
  fs::remove(out);
  countFaults(state, faults0);
}

void BM_ReadTin(benchmark::State& state) {
  std::size_t vertices = 0;
  const double faults0 = pageFaults();
  for (auto _ : state) {
    Tin tin = afm::terrain::readTin(g->tinPath);
    benchmark::DoNotOptimize(tin.vertices.data());
    vertices = tin.vertices.size();
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(fs::file_size(g->tinPath)));
  state.counters["vertices"] = static_cast<double>(vertices);
  countFaults(state, faults0);
}

void BM_ValidateTin(benchmark::State& state) {
  for (auto _ : state) {
    g->tin.validate("the benchmark TIN");
    benchmark::ClobberMemory();
  }
}

void BM_Isolines(benchmark::State& state) {
  std::size_t lines = 0, points = 0;
  const double faults0 = pageFaults();
  for (auto _ : state) {
    auto out = afm::terrain::isolines(g->tin, g->levels);
    benchmark::DoNotOptimize(out.data());
    lines = out.size();
    points = 0;
    for (const auto& l : out) points += l.points.size();
  }
  state.counters["levels"] = static_cast<double>(g->levels.size());
  state.counters["triangles"] = static_cast<double>(g->tin.triangles.size());
  state.counters["lines"] = static_cast<double>(lines);
  state.counters["points"] = static_cast<double>(points);
  countFaults(state, faults0);
}

// ---------------------------------------------------------------------------------------------
// The machine: what it costs to get 256 MiB of fresh memory from the kernel and touch each page
// once. Every large array afm allocates pays this once per process; on a virtual machine it can
// be many times what it is on a workstation, which explains much of a gap between the two
// memory modes.

void BM_FreshMemory(benchmark::State& state) {
  constexpr std::size_t kBytes = 256UL << 20;
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = threadCpuSeconds();
    void* p = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      break;
    }
    auto* bytes = static_cast<volatile char*>(p);
    for (std::size_t k = 0; k < kBytes; k += page) bytes[k] = 1;
    munmap(p, kBytes);
    cpu += threadCpuSeconds() - c0;
  }
  const double pages = static_cast<double>(state.iterations()) * static_cast<double>(kBytes / page);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(kBytes));
  state.counters["cpu_us_per_page"] = cpu * 1e6 / pages;
}

// ---------------------------------------------------------------------------------------------
// A console reporter that also keeps each benchmark's median, for the budget table.

class BudgetReporter : public benchmark::ConsoleReporter {
 public:
  explicit BudgetReporter(OutputOptions options) : ConsoleReporter(options) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (!median && !single) continue;
      const double toMs = r.time_unit == benchmark::kSecond        ? 1e3
                          : r.time_unit == benchmark::kMillisecond ? 1.0
                          : r.time_unit == benchmark::kMicrosecond ? 1e-3
                                                                   : 1e-6;
      times_[r.run_name.function_name] = {r.GetAdjustedRealTime() * toMs, r.GetAdjustedCPUTime() * toMs};
      if (auto it = r.counters.find("ratio"); it != r.counters.end()) ratio_ = it->second.value;
      if (auto it = r.counters.find("ratio_cpu"); it != r.counters.end()) ratioCpu_ = it->second.value;
      if (auto it = r.counters.find("cpu_us_per_page"); it != r.counters.end()) usPerPage_ = it->second.value;
    }
  }

  //! Prints the budget table; returns the number of budgets missed (a budget not run is not counted).
  //! The verdict is on wall-clock time; the CPU time beside it shows whether the machine was busy.
  int printBudgets(std::ostream& os) const {
    int missed = 0;
    bool busy = false;
    char line[256];
    os << "\nBudgets (medians of this run; memory: " << gMemoryMode << "):\n";
    std::snprintf(line, sizeof line, "  %-42s %9s %9s   %-12s %s\n", "", "wall", "CPU", "budget", "");
    os << line;
    auto row = [&](const char* what, double wall, double cpu, const char* unit, double budget) {
      if (!(wall > 0)) {
        std::snprintf(line, sizeof line, "  %-42s %9s %9s   <= %-6g %-2s  not run\n", what, "-", "-", budget, unit);
      } else {
        const bool met = wall <= budget;
        missed += met ? 0 : 1;
        busy = busy || wall > 1.15 * cpu;
        std::snprintf(line, sizeof line, "  %-42s %9.2f %9.2f   <= %-6g %-2s  %s\n", what, wall, cpu, budget, unit,
                      met ? "met" : "MISSED");
      }
      os << line;
    };
    auto time = [&](const char* name) {
      auto it = times_.find(name);
      return it == times_.end() ? std::pair<double, double>{-1, -1} : it->second;
    };
    row("import 1 M XYZ points / bare CGAL insert", ratio_, ratioCpu_, "x", kImportRatioBudget);
    const auto imp = time("Import/Xyz1M");
    const auto bare = time("BareCgal/Insert1M");
    if (imp.first > 0 && bare.first > 0) {
      std::snprintf(line, sizeof line, "    %-40s %9.0f %9.0f\n", "import of the XYZ file (ms)", imp.first, imp.second);
      os << line;
      std::snprintf(line, sizeof line, "    %-40s %9.0f %9.0f\n", "bare CGAL range insert (ms)", bare.first,
                    bare.second);
      os << line;
    }
    const auto read = time("TinFile/Read1M");
    row("read a 1 M-vertex .afmtin (readTin)", read.first, read.second, "ms", kReadTinBudgetMs);
    const auto iso = time("Isolines/20Levels2MTriangles");
    row("isolines, 20 levels, 2 M-triangle TIN", iso.first, iso.second, "ms", kIsolinesBudgetMs);
    if (usPerPage_ > 0) {
      std::snprintf(line, sizeof line,
                    "  fresh memory from the kernel: %.2f us of CPU per 4 KiB page (%.0f ms per 100 MB)\n", usPerPage_,
                    usPerPage_ * 1e-3 * (100e6 / 4096.0));
      os << line;
    }
    if (busy) {
      os << "  note: wall-clock time exceeds CPU time by more than 15 %: other work was running on this\n"
            "  machine, so these figures are too slow; run again when it is idle.\n";
    }
    return missed;
  }

 private:
  std::map<std::string, std::pair<double, double>> times_;  // median (wall, CPU) in ms
  double ratio_ = -1;
  double ratioCpu_ = -1;
  double usPerPage_ = -1;
};

//! Repetitions of each benchmark: AFM_BENCH_REPETITIONS, 5 unless set (1 for a quick smoke test).
int repetitions() {
  const char* r = std::getenv("AFM_BENCH_REPETITIONS");
  const int n = r != nullptr ? std::atoi(r) : 0;
  return n >= 1 ? n : 5;
}

void registerBenchmarks() {
  using benchmark::kMillisecond;
  const int reps = repetitions();
  // The heavy import pair: single iterations, repeated, so the ratio compares medians of the
  // same run. Keep these three in this order: the ratio reads the samples of the two before it.
  benchmark::RegisterBenchmark("Import/Xyz1M", BM_ImportXyz)
      ->Unit(kMillisecond)
      ->Iterations(1)
      ->Repetitions(reps)
      ->UseManualTime()
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("BareCgal/Insert1M", BM_BareCgalInsert)
      ->Unit(kMillisecond)
      ->Iterations(1)
      ->Repetitions(reps)
      ->UseManualTime()
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("Import/OverBareCgal", BM_ImportOverCgal)->Unit(kMillisecond)->Iterations(1);

  // Where the import's time goes, and an import that reprojects.
  benchmark::RegisterBenchmark("Import/ReadText1M", BM_ReadTextPoints)
      ->Unit(kMillisecond)
      ->Iterations(1)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("Import/Triangulate1M", BM_Triangulate)
      ->Unit(kMillisecond)
      ->Iterations(1)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("Import/Triangulate1MWithRepeats", BM_TriangulateWithRepeats)
      ->Unit(kMillisecond)
      ->Iterations(1)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("Import/Xyz1MGeographic", BM_ImportXyzGeographic)
      ->Unit(kMillisecond)
      ->Iterations(1)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();

  // The TIN file and the isolines.
  benchmark::RegisterBenchmark("TinFile/Write1M", BM_WriteTin)
      ->Unit(kMillisecond)
      ->Iterations(3)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("TinFile/Read1M", BM_ReadTin)
      ->Unit(kMillisecond)
      ->MinTime(1.0)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("TinFile/Validate2MTriangles", BM_ValidateTin)
      ->Unit(kMillisecond)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
  benchmark::RegisterBenchmark("Isolines/20Levels2MTriangles", BM_Isolines)
      ->Unit(kMillisecond)
      ->MinTime(1.0)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();

  // The machine.
  benchmark::RegisterBenchmark("Machine/FreshMemory256MiB", BM_FreshMemory)
      ->Unit(kMillisecond)
      ->Repetitions(reps)
      ->DisplayAggregatesOnly();
}

}  // namespace

int main(int argc, char** argv) {
  if (!setMemoryMode()) {
    std::cerr << "afm bench: cannot set the malloc policy for AFM_BENCH_MEMORY=" << gMemoryMode << "\n";
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("afm_bench_memory", gMemoryMode);

  Data data;
  try {
    data = makeData();
  } catch (const std::exception& e) {
    std::cerr << "afm bench: cannot make the benchmark data: " << e.what() << "\n";
    return 1;
  }
  g = &data;
  registerBenchmarks();

  BudgetReporter reporter(isatty(STDOUT_FILENO) != 0 ? benchmark::ConsoleReporter::OO_Color
                                                     : benchmark::ConsoleReporter::OO_None);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const int missed = reporter.printBudgets(std::cout);
  std::cout << std::flush;

  g = nullptr;
  if (!data.keepDir) {
    std::error_code ec;
    fs::remove_all(data.dir, ec);
  }
  const char* enforce = std::getenv("AFM_BENCH_ENFORCE");
  return enforce != nullptr && std::string(enforce) == "1" && missed > 0 ? 1 : 0;
}
