// Golden hashes: every example mission flown on the terrain it names, and the product
// commands on one run, each output file's hash compared with the table in
// tests/golden/hashes.txt. A change to any byte of a run directory, a TIN or a product
// fails here and names the file. When the change is intended, regenerate the table:
//
//     AFM_GOLDEN_UPDATE=1 ctest -R afm_golden_tests      (or scripts/golden-update.sh)
//
// The outputs are left in WORK (golden-work/ in this test's build directory) for diffing.
// The table holds the environment it was made in (GDAL, PROJ, Cairo, zlib, the C library,
// the compiler, the CPU): GeoPackage and GeoTIFF bytes and the CRS WKT in summary.json
// depend on those libraries' versions, so on another environment the test is skipped with
// a note saying how to make a table for it. "# also: …" lines name further environments
// checked to give every byte the same (CI's clang sanitizer build), where the test runs too.
#include <cairo.h>
#include <gdal.h>
#include <gnu/libc-version.h>
#include <gtest/gtest.h>
#include <proj.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "CliTestUtil.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Hash.hpp"

namespace fs = std::filesystem;
using afm::test::runAfm;

namespace {

const fs::path kSourceDir = AFM_SOURCE_DIR;
const fs::path kTablePath = kSourceDir / "tests" / "golden" / "hashes.txt";
constexpr const char* kRegenerate =
    "if the change is intended, regenerate the table with 'AFM_GOLDEN_UPDATE=1 ctest -R afm_golden_tests' "
    "(or scripts/golden-update.sh) and commit tests/golden/hashes.txt";
// GeoPackage writes the time of writing into gpkg_contents; GDAL takes it from here instead.
constexpr const char* kEnv = "OGR_CURRENT_DATE=2000-01-01T00:00:00.000Z AFM_NO_PROGRESS=1";

bool updating() {
  const char* v = std::getenv("AFM_GOLDEN_UPDATE");
  return v != nullptr && std::string(v) == "1";
}

//! The libraries and the machine whose versions the output bytes depend on.
std::string environment() {
  std::ostringstream s;
  s << "gdal " << GDALVersionInfo("RELEASE_NAME") << "; proj " << proj_info().release << "; cairo "
    << cairo_version_string() << "; zlib " << zlibVersion() << "; glibc " << gnu_get_libc_version() << "; ";
#if defined(__clang__)
  s << "clang " << __clang_major__ << "." << __clang_minor__;
#elif defined(__GNUC__)
  s << "gcc " << __GNUC__ << "." << __GNUC_MINOR__;
#else
  s << "compiler unknown";
#endif
#if defined(__x86_64__)
  s << "; x86_64";
#elif defined(__aarch64__)
  s << "; aarch64";
#else
  s << "; other cpu";
#endif
  return s.str();
}

struct Entry {
  std::string hash;
  std::uintmax_t bytes = 0;
};

//! hashes.txt: comment lines, "# environment: …", "# also: …" lines, then "HASH BYTES PATH" a line.
struct Table {
  std::string environment;
  std::vector<std::string> also;  //!< other environments that give the same bytes
  std::map<std::string, Entry> entries;
  bool dirty = false;

  void load() {
    std::ifstream f(kTablePath);
    for (std::string line; std::getline(f, line);) {
      if (line.rfind("# environment: ", 0) == 0) {
        environment = line.substr(15);
      } else if (line.rfind("# also: ", 0) == 0) {
        also.push_back(line.substr(8));
      } else if (!line.empty() && line[0] != '#') {
        std::istringstream l(line);
        Entry e;
        std::string path;
        l >> e.hash >> e.bytes >> path;
        entries[path] = e;
      }
    }
  }

  void save() const {
    std::string out =
        "# afm's golden hashes: every output file of the example missions (tests/golden/GoldenTest.cpp)\n"
        "# and of the product commands on one run, FNV-1a 64 of its bytes, its size, its path.\n"
        "# Regenerate: AFM_GOLDEN_UPDATE=1 ctest -R afm_golden_tests (or scripts/golden-update.sh).\n"
        "# environment: " +
        environment + "\n";
    for (const auto& a : also) out += "# also: " + a + "\n";
    for (const auto& [path, e] : entries) out += e.hash + " " + std::to_string(e.bytes) + " " + path + "\n";
    afm::writeFileAtomically(kTablePath, out);
  }
};

Table& table() {
  static Table t = [] {
    Table x;
    x.load();
    return x;
  }();
  return t;
}

//! The scratch tree all outputs go to, relative paths only so that the files do not hold
//! this machine's paths: WORK/examples and WORK/data link to the source tree.
const fs::path& work() {
  static const fs::path dir = [] {
    const fs::path d = fs::current_path() / "golden-work";
    fs::remove_all(d);
    fs::create_directories(d / "logs");
    fs::create_directories(d / "runs");
    fs::create_directory_symlink(kSourceDir / "examples", d / "examples");
    fs::create_directory_symlink(kSourceDir / "data", d / "data");
    return d;
  }();
  return dir;
}

//! Runs afm in WORK; a failure is fatal to the calling test.
void runInWork(const std::string& tag, const std::string& args) {
  const auto r = runAfm(work() / "logs", tag, args, work(), kEnv);
  ASSERT_EQ(r.code, 0) << "afm " << args << "\n" << r.err;
}

//! Every regular file under WORK/rel (or rel itself), as paths relative to WORK, sorted.
std::vector<std::string> filesUnder(const std::string& rel) {
  std::vector<std::string> out;
  const fs::path p = work() / rel;
  if (fs::is_regular_file(p)) return {rel};
  for (const auto& e : fs::recursive_directory_iterator(p)) {
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), work()).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

//! Compares the files of one group (all table paths starting with `prefix`) with the table,
//! or, when updating, replaces the group's entries.
void checkGroup(const std::string& prefix, const std::vector<std::string>& files) {
  auto& t = table();
  std::map<std::string, Entry> now;
  for (const auto& f : files) now[f] = {afm::hashFile(work() / f), fs::file_size(work() / f)};
  if (updating()) {
    std::erase_if(t.entries, [&](const auto& kv) { return kv.first.rfind(prefix, 0) == 0; });
    t.entries.insert(now.begin(), now.end());
    t.environment = environment();
    t.dirty = true;
    return;
  }
  for (const auto& [path, e] : now) {
    auto it = t.entries.find(path);
    if (it == t.entries.end()) {
      ADD_FAILURE() << path << " is new: the table has no hash for it (" << e.hash << ", " << e.bytes << " bytes); "
                    << kRegenerate;
    } else if (it->second.hash != e.hash) {
      ADD_FAILURE() << path << " changed: " << e.hash << " (" << e.bytes << " bytes), the table has " << it->second.hash
                    << " (" << it->second.bytes << " bytes); the file is " << (work() / path).string() << "; "
                    << kRegenerate;
    }
  }
  for (const auto& [path, e] : t.entries) {
    if (path.rfind(prefix, 0) == 0 && now.find(path) == now.end()) {
      ADD_FAILURE() << path << " was not written, but the table has it; " << kRegenerate;
    }
  }
}

//! The terrains the examples fly over, imported as the README and the examples' comments say.
const std::map<std::string, std::string>& terrainImports() {
  static const std::map<std::string, std::string> m = {
      {"basin.afmtin", "import data/synthetic/charles_basin.xyz -o basin.afmtin --json basin.import.json"},
      {"portsmouth.afmtin",
       "import data/portsmouth_harbor_sh2007/sh2007.bag --max-edge-m 1.5 -o portsmouth.afmtin "
       "--json portsmouth.import.json"},
      {"boston.afmtin",
       "import data/boston_harbor_enc/boston_harbor_enc_points_utm19n.xyz --s-srs EPSG:32619 "
       "--clip data/boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg:DEPARE "
       "--clip data/boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg:DRGARE "
       "--exclude data/boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg:LNDARE "
       "-o boston.afmtin --json boston.import.json"},
  };
  return m;
}

//! Imports a terrain once per test program.
void ensureTerrain(const std::string& tin) {
  static std::set<std::string> done;
  if (done.count(tin) != 0) return;
  auto it = terrainImports().find(tin);
  ASSERT_NE(it, terrainImports().end()) << "no import is known for the terrain '" << tin << "'";
  ASSERT_NO_FATAL_FAILURE(runInWork("import-" + tin, it->second));
  done.insert(tin);
}

//! The terrain an example names in its "afm simulate … --terrain T" comment line.
std::string terrainOf(const std::string& mission) {
  std::ifstream f(kSourceDir / "examples" / (mission + ".msn"));
  for (std::string line; std::getline(f, line);) {
    const auto sim = line.find("afm simulate ");
    const auto opt = line.find("--terrain ");
    if (line.rfind('#', 0) == 0 && sim != std::string::npos && opt != std::string::npos) {
      std::istringstream s(line.substr(opt + 10));
      std::string t;
      s >> t;
      return t;
    }
  }
  return {};
}

//! Flies an example into WORK/runs/NAME once per test program.
void ensureRun(const std::string& mission) {
  static std::set<std::string> done;
  if (done.count(mission) != 0) return;
  const std::string tin = terrainOf(mission);
  ASSERT_FALSE(tin.empty()) << "examples/" << mission
                            << ".msn has no '#   afm simulate … --terrain T' comment naming its terrain";
  ASSERT_NO_FATAL_FAILURE(ensureTerrain(tin));
  ASSERT_NO_FATAL_FAILURE(runInWork("simulate-" + mission, "simulate examples/" + mission + ".msn --terrain " + tin +
                                                               " -o runs/" + mission + " --json runs/" + mission +
                                                               ".simulate.json"));
  done.insert(mission);
}

std::vector<std::string> exampleMissions() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kSourceDir / "examples")) {
    if (e.path().extension() == ".msn") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

//! Writes the table at the end of an updating run, when every test passed.
class TableWriter : public ::testing::Environment {
 public:
  void SetUp() override {
    const auto& also = table().also;
    if (!updating() && !table().environment.empty() && table().environment != environment() &&
        std::find(also.begin(), also.end(), environment()) == also.end()) {
      skip_ = "the table was made with " + table().environment + ", this machine has " + environment() +
              "; the bytes of GeoPackages, GeoTIFFs and the CRS WKT differ between those versions. Make a table "
              "for this machine with AFM_GOLDEN_UPDATE=1 (and do not commit it unless it is the reference "
              "environment, Debian 12)";
    }
  }
  void TearDown() override {
    if (!table().dirty) return;
    if (::testing::UnitTest::GetInstance()->failed_test_count() > 0) {
      std::cerr << "golden: a test failed, so " << kTablePath << " was not rewritten\n";
      return;
    }
    table().save();
    std::cerr << "golden: wrote " << table().entries.size() << " hashes to " << kTablePath << "\n";
  }
  static const std::string& skipReason() { return skip_; }

 private:
  static inline std::string skip_;
};

const auto* const kTableWriter = ::testing::AddGlobalTestEnvironment(new TableWriter);

#define AFM_GOLDEN_SKIP_IF_OTHER_ENVIRONMENT() \
  if (!TableWriter::skipReason().empty()) GTEST_SKIP() << TableWriter::skipReason()

}  // namespace

TEST(Golden, TerrainImports) {
  AFM_GOLDEN_SKIP_IF_OTHER_ENVIRONMENT();
  for (const auto& [tin, args] : terrainImports()) {
    ASSERT_NO_FATAL_FAILURE(ensureTerrain(tin));
    const std::string report = fs::path(tin).stem().string() + ".import.json";
    checkGroup(tin, {tin});
    checkGroup(report, {report});
  }
}

class GoldenMission : public ::testing::TestWithParam<std::string> {};

// The whole run directory and the simulate report.
TEST_P(GoldenMission, RunDirectory) {
  AFM_GOLDEN_SKIP_IF_OTHER_ENVIRONMENT();
  const std::string m = GetParam();
  ASSERT_NO_FATAL_FAILURE(ensureRun(m));
  const auto files = filesUnder("runs/" + m);
  ASSERT_GE(files.size(), 6U) << "runs/" << m << " holds only " << files.size() << " files";
  checkGroup("runs/" + m + "/", files);
  checkGroup("runs/" + m + ".simulate.json", {"runs/" + m + ".simulate.json"});
}

INSTANTIATE_TEST_SUITE_P(Examples, GoldenMission, ::testing::ValuesIn(exampleMissions()),
                         [](const auto& p) { return p.param; });

// The product commands on the appendix A run (trench_finder over the basin) and the basin TIN.
TEST(Golden, Products) {
  AFM_GOLDEN_SKIP_IF_OTHER_ENVIRONMENT();
  ASSERT_NO_FATAL_FAILURE(ensureRun("thesis_appendix_a"));
  ASSERT_NO_FATAL_FAILURE(ensureRun("lawnmower_baseline"));
  fs::create_directories(work() / "products");
  const std::string run = "runs/thesis_appendix_a";
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"contour-tin-gpkg", "contour basin.afmtin --levels 6,7 -o products/isobaths.gpkg --json products/isobaths.json"},
      {"contour-tin-geojson", "contour basin.afmtin --interval 2 -o products/isobaths.geojson"},
      {"contour-run", "contour " + run + " --method both -o products/mapped_7m.gpkg --json products/mapped_7m.json"},
      {"contour-run-geojson", "contour " + run + " --level 7 -o products/mapped_7m.geojson"},
      {"contour-compare",
       "contour-compare products/mapped_7m.gpkg --truth basin.afmtin --level 7 -o products/compare_7m.json"},
      {"contour-compare-vector",
       "contour-compare products/mapped_7m.geojson --truth products/isobaths.gpkg --level 7 "
       "-o products/compare_7m_vector.json"},
      {"metrics", "metrics " + run +
                      " --truth basin.afmtin --baseline runs/lawnmower_baseline --hits --json products/metrics.json"},
      {"export-geotiff-feature",
       "export-geotiff " + run + " --layer feature -o products/feature.tif --json products/feature.tif.json"},
      {"export-geotiff-depth", "export-geotiff " + run + " --layer depth -o products/depth.tif"},
      {"export-geotiff-tin", "export-geotiff basin.afmtin --cell-size-m 5 -o products/truth_5m.tif"},
      {"export-vector-gpkg", "export-vector " + run + " -o products/run.gpkg --json products/run.gpkg.json"},
      {"export-vector-geojson", "export-vector " + run + " -o products/run.geojson"},
      {"plot", "plot " + run + " --truth basin.afmtin -o products/appendix_a.png --json products/appendix_a.png.json"},
  };
  for (const auto& [tag, args] : commands) ASSERT_NO_FATAL_FAILURE(runInWork(tag, args));
  checkGroup("products/", filesUnder("products"));
}
