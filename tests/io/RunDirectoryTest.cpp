#include "afm/io/RunDirectory.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "EndlessLine.hpp"
#include "TestSupport.hpp"
#include "afm/core/Error.hpp"
#include "afm/geo/Crs.hpp"

#include <nlohmann/json.hpp>

namespace afm::io {
namespace {

const char* kSummary = R"({"mission": {"name": "tiny"},
  "frame": {"crs": null, "origin": {"x": 328500.0, "y": 4690100.0}}})";

TEST(CsvTable, ReadsNumbersTextAndEmptyFields) {
  test::ScratchDir dir;
  test::writeFile(dir / "t.csv", "t,north,state\n0.0,1.5,a b\r\n1.0,,leg 2\n");
  const CsvTable t = readCsvTable(dir / "t.csv", {"state"}, {"t", "state"});
  ASSERT_EQ(t.rows(), 2U);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"t", "north", "state"}));
  EXPECT_DOUBLE_EQ(t.numbers("north")[0], 1.5);
  EXPECT_TRUE(std::isnan(t.numbers("north")[1]));
  EXPECT_EQ(t.text("state")[1], "leg 2");
  EXPECT_TRUE(t.has("t"));
  EXPECT_FALSE(t.has("east"));
}

TEST(CsvTable, OnlyTheNumericColumnsAskedForAreNumbersAndAByteOrderMarkIsNotPartOfTheHeader) {
  test::ScratchDir dir;
  test::writeFile(dir / "t.csv", "\xEF\xBB\xBFt,note,north\n0.0,at the pier,1.5\n1.0,x,2\n");
  const CsvTable t = readCsvNumbers(dir / "t.csv", {"t", "north"}, {"t", "north"});
  ASSERT_EQ(t.rows(), 2U);
  EXPECT_EQ(t.columns(), (std::vector<std::string>{"t", "note", "north"}));
  EXPECT_DOUBLE_EQ(t.numbers("north")[1], 2);
  EXPECT_EQ(t.text("note")[0], "at the pier");
  EXPECT_THROW((void)readCsvTable(dir / "t.csv", {}, {"t"}), ParseError);  // 'at the pier' is not a number
}

TEST(FixRows, ARunsOwnFixesFileGivesItsRowsWithStatusOk) {
  test::ScratchDir dir;
  test::writeFile(dir / "fixes.csv",
                  "t,kind,status,north,east,true_north,true_east,error_m,sigma_m\n"
                  "0.0,gps_launch,ok,600,1000,600,1000,0,3\n"
                  "10.0,lbl,outlier,601,1001,,,,5\n"
                  "20.0,,ok,602,1002,,,,1.5\n");
  const std::vector<FixRow> rows = readFixRows(dir / "fixes.csv", "north", "east");
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].kind, "gps_launch");
  EXPECT_DOUBLE_EQ(rows[1].t, 20);
  EXPECT_DOUBLE_EQ(rows[1].a, 602);
  EXPECT_DOUBLE_EQ(rows[1].b, 1002);
  EXPECT_DOUBLE_EQ(rows[1].sigmaM, 1.5);
  EXPECT_EQ(rows[1].kind, "fix");
  EXPECT_EQ(rows[1].line, 4U);
  test::writeFile(dir / "bad.csv", "t,north,east,sigma_m\n0,1,2,0\n");
  try {
    (void)readFixRows(dir / "bad.csv", "north", "east");
    FAIL() << "a σ of 0 was accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "bad.csv").string() + ":2: sigma_m is 0, but should be greater than 0 (the fix's 1σ, m)");
  }
}

TEST(CsvTable, ErrorsNameFileLineAndColumn) {
  test::ScratchDir dir;
  test::writeFile(dir / "a.csv", "t,north\n0,1\n1,x\n");
  EXPECT_EQ(test::messageOf([&] { (void)readCsvTable(dir / "a.csv"); }),
            (dir / "a.csv").string() + ":3: column 'north' is 'x', which is not a number");
  test::writeFile(dir / "b.csv", "t,north\n0,1,2\n");
  EXPECT_EQ(test::messageOf([&] { (void)readCsvTable(dir / "b.csv"); }),
            (dir / "b.csv").string() + ":2: 3 fields, but the header names 2");
  EXPECT_EQ(test::messageOf([&] { (void)readCsvTable(dir / "a.csv", {}, {"east"}); }),
            (dir / "a.csv").string() + ":1: the header has no column 'east'");
  // A column named twice (found by fuzz_fixes: "t,t,north,east,sigma_m").
  test::writeFile(dir / "c.csv", "t,t,north\n0,,60\n");
  EXPECT_EQ(test::messageOf([&] { (void)readCsvTable(dir / "c.csv"); }),
            (dir / "c.csv").string() + ":1: the header names the column 't' twice; give each column once");
  EXPECT_THROW((void)readCsvTable(dir / "missing.csv"), IoError);
  EXPECT_THROW((void)readCsvTable(dir / "a.csv").text("t"), ParseError);
}

TEST(CsvTable, ATenGigabyteLineIsAParseErrorAfterAboutAMebibyteRead) {
  test::ScratchDir dir;
  test::EndlessLine line(dir.path() / "fixes.csv", "t,north,east,sigma_m\n0,1,2,3\n");
  EXPECT_EQ(
      test::messageOf([&] {
        (void)readCsvTable(line.path(), {"kind"}, {"t", "north", "east", "sigma_m"});
      }),
      line.path().string() + ":3: the line is longer than 1048576 bytes, the longest afm reads; is this a text file?");
  EXPECT_LT(line.written(), 8U << 20);
}

TEST(RunDirectory, OpensTheSummaryAndFrame) {
  test::ScratchDir dir;
  test::writeFile(dir / "summary.json", kSummary);
  const RunDirectory run = openRunDirectory(dir.path());
  EXPECT_EQ(run.missionName, "tiny");
  EXPECT_DOUBLE_EQ(run.frame.originX, 328500.0);
  EXPECT_DOUBLE_EQ(run.frame.originY, 4690100.0);
  EXPECT_FALSE(run.hasMaps());
  EXPECT_EQ(test::messageOf([&] { (void)run.pings(); }),
            "the run directory " + dir.path().string() +
                " has no pings.csv; give a complete run directory written by afm simulate or afm import-log");
}

TEST(RunDirectory, ReadsTheFrameCrsInTheReportShapeAndTheOlderOne) {
  test::ScratchDir dir;
  const geo::Crs utm = geo::Crs::fromUserText("EPSG:32619", "test");
  nlohmann::json now = {{"frame",
                         {{"crs", {{"name", utm.name()}, {"code", "EPSG:32619"}, {"wkt", utm.wkt()}}},
                          {"origin", {{"x", 1.0}, {"y", 2.0}}}}}};
  test::writeFile(dir / "summary.json", now.dump());
  EXPECT_EQ(openRunDirectory(dir.path()).frame.crs.authorityCode(), "EPSG:32619");
  nlohmann::json older = {
      {"frame", {{"crs", utm.name()}, {"crs_wkt", utm.wkt()}, {"origin", {{"x", 1.0}, {"y", 2.0}}}}}};
  test::writeFile(dir / "summary.json", older.dump());
  EXPECT_EQ(openRunDirectory(dir.path()).frame.crs.authorityCode(), "EPSG:32619");
}

TEST(RunDirectory, AFrameCrsThatIsNotWktIsRefusedNotLookedUpByName) {
  // fuzz_rundir: "EPSGstate9" made PROJ search its database for a CRS of that name, for
  // seconds. The frame holds WKT, as afm writes it; a name or code there is refused.
  test::ScratchDir dir;
  for (const std::string text : {"EPSGstate9", "EPSG:32619", "WGS 84 / UTM zone 19N", "+proj=utm +zone=19"}) {
    SCOPED_TRACE(text);
    const nlohmann::json summary = {
        {"frame", {{"crs", "UTM"}, {"crs_wkt", text}, {"origin", {{"x", 1.0}, {"y", 2.0}}}}}};
    test::writeFile(dir / "summary.json", summary.dump());
    EXPECT_EQ(test::messageOf([&] { (void)openRunDirectory(dir.path()); }),
              "the CRS of " + (dir / "summary.json").string() + " is not a valid WKT coordinate reference system");
    EXPECT_THROW((void)openRunDirectory(dir.path()), CrsError);
  }
}

TEST(RunDirectory, RejectsWhatIsNotARun) {
  test::ScratchDir dir;
  EXPECT_THROW((void)openRunDirectory(dir / "nowhere"), IoError);
  EXPECT_THROW((void)openRunDirectory(dir.path()), IoError);  // no summary.json
  test::writeFile(dir / "summary.json", "{not json");
  EXPECT_THROW((void)openRunDirectory(dir.path()), ParseError);
  test::writeFile(dir / "summary.json", R"({"frame": {"crs": null}})");
  EXPECT_EQ(test::messageOf([&] { (void)openRunDirectory(dir.path()); }),
            (dir / "summary.json").string() + " has no frame with a crs and origin x, y");
  test::writeFile(dir / "summary.json", R"({"frame": {"crs": "UTM", "origin": {"x": 1, "y": 2}}})");
  EXPECT_THROW((void)openRunDirectory(dir.path()), ParseError);
}

}  // namespace
}  // namespace afm::io
