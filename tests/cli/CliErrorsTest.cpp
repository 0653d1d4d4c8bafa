// The afm command line: version, help, usage errors, and every bad input's exit code and
// one-line message, with no output or temporary file left behind (docs/errors.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"
#include "TestSupport.hpp"

namespace afm::test {
namespace {

//! A scratch directory with an empty "out" directory for the command's outputs.
struct CliDirs {
  ScratchDir scratch;
  std::filesystem::path out = scratch / "out";
  CliDirs() { std::filesystem::create_directories(out); }
  RunResult run(const std::string& tag, const std::string& args, const std::string& env = "") const {
    return runAfm(scratch.path(), tag, args, scratch.path(), env);
  }
};

//! The command failed with `code`, printed exactly `line` on stderr and nothing on stdout.
void expectFailure(const RunResult& r, int code, const std::string& line) {
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_EQ(r.err, line + "\n");
  EXPECT_EQ(r.out, "");
}

TEST(CliBasics, VersionPrintsTheVersion) {
  CliDirs d;
  const auto r = d.run("version", "--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "afm 0.1.0\n");
  EXPECT_EQ(r.err, "");
}

TEST(CliBasics, HelpExitsZeroAndListsCommandsAndOptions) {
  CliDirs d;
  auto r = d.run("help", "--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "");
  for (const char* c : {"import", "info", "contour", "synth", "--version"}) {
    EXPECT_NE(r.out.find(c), std::string::npos) << "afm --help does not mention " << c;
  }
  r = d.run("import-help", "import --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "");
  for (const char* o : {"--output", "--columns", "--skip-bad-lines", "--s-srs", "--t-srs", "--clip", "--exclude",
                        "--max-edge-m", "--z-positive"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << "afm import --help does not mention " << o;
  }
  r = d.run("contour-help", "contour --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--levels"), std::string::npos);
  EXPECT_TRUE(filesIn(d.out).empty());
}

TEST(CliBasics, UnknownCommandsAndOptionsAreUsageErrorsOnOneLine) {
  CliDirs d;
  auto r = d.run("unknown", "frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  const std::string prefix = "afm: error: unknown command 'frobnicate'; the commands are: ";
  const std::string suffix = "; run 'afm --help' for the options";
  EXPECT_EQ(r.errLines()[0].rfind(prefix, 0), 0U) << r.err;
  EXPECT_TRUE(r.errLines()[0].size() > suffix.size() &&
              r.errLines()[0].compare(r.errLines()[0].size() - suffix.size(), suffix.size(), suffix) == 0)
      << r.err;
  for (const char* c : {"import", "info", "contour", "synth"}) {
    EXPECT_NE(r.errLines()[0].find(c, prefix.size()), std::string::npos) << "the list lacks " << c << ": " << r.err;
  }
  r = d.run("unknown-global-option", "--frobnicate import a.xyz -o out/a.afmtin");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.errLines()[0].rfind("afm", 0), 0U) << r.err;
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("unknown command"), std::string::npos) << "import is a command: " << r.err;
  r = d.run("none", "");
  expectFailure(r, 2,
                "afm: error: no command given; the commands are: import, info, simulate, metrics, contour, "
                "contour-compare, correct-nav, import-log, export-log, export-geotiff, export-vector, plot, synth, "
                "sweep; run 'afm --help' for the options");
  r = d.run("unknown-option", "import a.xyz -o out/a.afmtin --frobnicate");
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.errLines()[0].rfind("afm import: error: ", 0), 0U) << r.err;
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  r = d.run("no-output", "import a.xyz");
  expectFailure(r, 2, "afm import: error: --output is required; run 'afm import --help' for the options");
  r = d.run("bad-z", "import a.xyz -o out/a.afmtin --z-positive sideways");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_NE(r.err.find("sideways"), std::string::npos) << r.err;
  EXPECT_TRUE(filesIn(d.out).empty());
}

struct BadInput {
  const char* name;      //!< test name
  const char* file;      //!< the input's file name
  const char* contents;  //!< nullptr: do not create it
  const char* extra;     //!< further options
  int code;
  const char* message;  //!< after "afm import: error: "
};

const char* const kGood = "0 0 1\n10 0 2\n0 10 3\n10 10 4\n";
const char* const kAsciiGrid =
    "ncols 3\nnrows 3\nxllcorner 330000\nyllcorner 4690000\ncellsize 10\nNODATA_value -9999\n"
    "1 2 3\n4 5 6\n7 8 9\n";

const std::vector<BadInput> kBadInputs = {
    BadInput{"missing", "MISSING.xyz", nullptr, "", 3, "cannot open 'MISSING.xyz': no such file"},
    BadInput{"empty", "empty.xyz", "", "--s-srs EPSG:32619", 4,
             "empty.xyz holds no points; give a file with one x, y, z point a line"},
    BadInput{"decimal_commas", "commas.xyz", "0.0 0.0 1.5\n10.0 0.0 3,5\n0.0 10.0 2.5\n", "--s-srs EPSG:32619", 4,
             "commas.xyz:2: z value '3,5' has a decimal comma; afm reads numbers with a decimal point, "
             "whatever the locale"},
    BadInput{"decimal_commas_first_line", "commas1.xyz", "0,5 0,5 1,5\n10,5 0,5 3,5\n", "--s-srs EPSG:32619", 4,
             "commas1.xyz:1: x value '0,5' has a decimal comma; afm reads numbers with a decimal point, "
             "whatever the locale"},
    BadInput{"two_columns", "two.csv", "x,y,z\n0,0,1\n10,0\n", "--s-srs EPSG:32619", 4,
             "two.csv:3: the line has 2 comma-separated columns, but column 3 is needed for x, y and z"},
    BadInput{"nan_depth", "nan.xyz", "0 0 1\n10 0 nan\n0 10 3\n", "--s-srs EPSG:32619", 4,
             "nan.xyz:2: z value 'nan' is not a finite number; remove the line or use --skip-bad-lines"},
    BadInput{"collinear", "line.xyz", "0 0 1\n10 10 2\n20 20 3\n", "--s-srs EPSG:32619", 6,
             "the points of line.xyz cannot be triangulated: all 3 distinct points lie on one line, so no "
             "triangle can be formed"},
    BadInput{"raster_without_crs", "grid.asc", kAsciiGrid, "", 5,
             "grid.asc carries no CRS; give its CRS with --s-srs (for example --s-srs EPSG:32619)"},
    BadInput{"text_without_crs", "nocrs.xyz", kGood, "", 5,
             "nocrs.xyz carries no CRS; give its CRS with --s-srs (for example --s-srs EPSG:32619)"},
    BadInput{"unknown_crs", "good.xyz", kGood, "--s-srs EPSG:999999", 5,
             "--s-srs 'EPSG:999999' is not a known coordinate reference system; give e.g. 'EPSG:32619', a WKT "
             "string or a PROJ string"},
    BadInput{"geographic_t_srs", "good.xyz", kGood, "--s-srs EPSG:32619 --t-srs EPSG:4326", 2,
             "--t-srs 'EPSG:4326' is not a projected CRS; afm works in metres, so give e.g. a UTM zone such as "
             "EPSG:32619"},
    BadInput{"not_a_format", "notes.bag", "not a BAG\n", "", 4,
             "'notes.bag' is not a raster or vector format GDAL can read; afm reads XYZ/CSV text (.xyz .csv "
             ".txt .tsv .dat), GDAL rasters and OGR vector files"},
    BadInput{"missing_clip", "good.xyz", kGood, "--s-srs EPSG:32619 --clip water.gpkg:DEPARE", 3,
             "cannot open polygon file 'water.gpkg': no such file"}};

// One test program run for all the cases (each starts afm once), each case in its own directory.
TEST(CliBadImport, ExitsWithTheDocumentedCodeAndOneLineAndWritesNothing) {
  ScratchDir scratch;
  for (const auto& c : kBadInputs) {
    SCOPED_TRACE(c.name);
    const auto dir = scratch / c.name;
    std::filesystem::create_directories(dir / "out");
    if (c.contents != nullptr) writeText(dir / c.file, c.contents);
    const auto r =
        runAfm(scratch.path(), c.name, std::string("import ") + c.file + " -o out/out.afmtin " + c.extra, dir);
    expectFailure(r, c.code, std::string("afm import: error: ") + c.message);
    EXPECT_EQ(filesIn(dir / "out"), std::vector<std::string>{}) << "an output or temporary file was left behind";
  }
}

TEST(CliBadImport, OutputDirectoryThatDoesNotExistIsCreated) {
  CliDirs d;
  writeText(d.scratch / "good.xyz", kGood);
  auto r = d.run("import", "import good.xyz --s-srs EPSG:32619 -o out/no/such/dir/t.afmtin");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(filesIn(d.out / "no" / "such" / "dir"), std::vector<std::string>{"t.afmtin"});
  // A file where a directory should be cannot be made one: an I/O error naming both.
  writeText(d.out / "plain", "a file\n");
  r = d.run("import-blocked", "import good.xyz --s-srs EPSG:32619 -o out/plain/t.afmtin");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.err.rfind("afm import: error: cannot create the directory 'out/plain' for 'out/plain/t.afmtin': ", 0), 0U)
      << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(CliBadImport, SkipBadLinesImportsTheRest) {
  CliDirs d;
  writeText(d.scratch / "dirty.xyz", "0 0 1\n10 0 nan\n10 0 2\n5 5\n0 10 3\n");
  const auto r = d.run("import", "import dirty.xyz --s-srs EPSG:32619 --skip-bad-lines -o out/t.afmtin");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report.at("inputs")[0].at("rejected").at("malformed_lines"), 1);
  EXPECT_EQ(report.at("inputs")[0].at("rejected").at("non_finite"), 1);
  EXPECT_EQ(report.at("vertices"), 3);
  EXPECT_EQ(filesIn(d.out), std::vector<std::string>{"t.afmtin"});
}

TEST(CliInfoErrors, TruncatedCorruptAndMissingTinFiles) {
  CliDirs d;
  writeText(d.scratch / "good.xyz", kGood);
  auto r = d.run("import", "import good.xyz --s-srs EPSG:32619 -o good.afmtin");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string bytes = slurp(d.scratch / "good.afmtin");
  ASSERT_GT(bytes.size(), 200U);

  writeText(d.scratch / "trunc.afmtin", bytes.substr(0, 200));
  r = d.run("info-trunc", "info trunc.afmtin --json out/info.json");
  expectFailure(r, 4,
                "afm info: error: 'trunc.afmtin' is truncated: 200 bytes of the " + std::to_string(bytes.size()) +
                    " its header announces");

  writeText(d.scratch / "short.afmtin", bytes.substr(0, 20));
  r = d.run("info-short", "info short.afmtin");
  expectFailure(r, 4, "afm info: error: 'short.afmtin' is truncated: 20 bytes, shorter than the TIN header");

  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5A);
  writeText(d.scratch / "corrupt.afmtin", flipped);
  r = d.run("info-corrupt", "info corrupt.afmtin");
  expectFailure(r, 4,
                "afm info: error: 'corrupt.afmtin' is corrupt: its checksum does not match its contents; re-run "
                "'afm import'");

  writeText(d.scratch / "text.afmtin", "0 0 1\n10 0 2\n0 10 3\n");
  r = d.run("info-text", "info text.afmtin");
  expectFailure(r, 4, "afm info: error: 'text.afmtin' is not an afm TIN file (.afmtin); create one with 'afm import'");

  r = d.run("info-missing", "info missing.afmtin");
  expectFailure(r, 3, "afm info: error: cannot open 'missing.afmtin': no such file");

  // contour refuses the truncated file the same way and writes nothing.
  r = d.run("contour-trunc", "contour trunc.afmtin --levels 2 -o out/x.gpkg");
  expectFailure(r, 4,
                "afm contour: error: 'trunc.afmtin' is truncated: 200 bytes of the " + std::to_string(bytes.size()) +
                    " its header announces");
  EXPECT_TRUE(filesIn(d.out).empty());
}

}  // namespace
}  // namespace afm::test
