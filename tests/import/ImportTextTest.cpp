// Text inputs (XYZ/CSV) read by afm import: delimiters, header and comment lines, column
// selection, skipped lines and locale independence.
#include <clocale>
#include <string>
#include <vector>

#include "ImportTestUtil.hpp"
#include "TestSupport.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::test {
namespace {

using terrain::ImportOptions;
using terrain::importTin;
using terrain::readTextPoints;

// Five soundings, not collinear, with values that need every digit to come back exactly.
const std::vector<MapPoint> kPoints = {{327600.25, 4690400.5, 3.125},
                                       {327610.75, 4690401.0, 4.5},
                                       {327605.5, 4690412.25, 0.0625},
                                       {327615.125, 4690410.875, 12.75},
                                       {327602.0, 4690420.0, 7.0}};
const char* const kText[] = {"327600.25",   "4690400.5", "3.125",      "327610.75", "4690401.0",
                             "4.5",         "327605.5",  "4690412.25", "0.0625",    "327615.125",
                             "4690410.875", "12.75",     "327602",     "4690420",   "7.0"};

std::string table(const std::string& delimiter, const std::string& header) {
  std::string s = header.empty() ? "" : header + "\n";
  for (int i = 0; i < 5; ++i) {
    s += std::string(kText[3 * i]) + delimiter + kText[3 * i + 1] + delimiter + kText[3 * i + 2] + "\n";
  }
  return s;
}

void expectPoints(const terrain::RawPoints& pts) {
  ASSERT_EQ(pts.x.size(), kPoints.size());
  ASSERT_EQ(pts.y.size(), kPoints.size());
  ASSERT_EQ(pts.depth.size(), kPoints.size());
  for (std::size_t i = 0; i < kPoints.size(); ++i) {
    EXPECT_EQ(pts.x[i], kPoints[i].x) << "point " << i + 1;
    EXPECT_EQ(pts.y[i], kPoints[i].y) << "point " << i + 1;
    EXPECT_EQ(pts.depth[i], kPoints[i].depth) << "point " << i + 1;
  }
}

struct DelimiterCase {
  const char* name;
  const char* delimiter;
  const char* reported;
};

TEST(ImportText, EveryDelimiterReadsEveryValueExactlyWithoutAndWithAHeader) {
  ScratchDir dir;
  for (const auto& c : {DelimiterCase{"comma", ",", "comma"}, DelimiterCase{"comma_blank", ", ", "comma"},
                        DelimiterCase{"semicolon", ";", "semicolon"}, DelimiterCase{"tab", "\t", "tab"},
                        DelimiterCase{"space", " ", "blank"}, DelimiterCase{"spaces", "   ", "blank"},
                        DelimiterCase{"tabs_and_spaces", " \t ", "tab"}}) {
    for (const bool header : {false, true}) {
      const auto path = dir / (std::string(c.name) + (header ? "-header.csv" : ".xyz"));
      SCOPED_TRACE(path.string());
      const std::string d = c.delimiter;
      writeText(path, "# soundings\n" + table(d, header ? "x" + d + "y" + d + "depth" : ""));
      const auto pts = readTextPoints(path.string(), optionsFor(path));
      expectPoints(pts);
      EXPECT_EQ(pts.info.at("delimiter"), c.reported);
      EXPECT_EQ(pts.info.at("columns"), nlohmann::json({1, 2, 3}));
      EXPECT_EQ(pts.info.at("points"), 5);
      EXPECT_EQ(pts.crs.authorityCode(), "EPSG:32619");  // from --s-srs
    }
  }
}

TEST(ImportText, CommentLinesGiveCrsAndOriginAndAreSkippedAnywhere) {
  ScratchDir dir;
  const auto path = dir / "commented.xyz";
  std::string body = table(",", "x,y,z");
  body.insert(body.find('\n', body.find('\n') + 1) + 1, "# a comment between data lines\n\n");
  writeText(path, "# survey of the basin\n# crs: EPSG:32619\n#origin: 327600.00,4690400.00\n\n" + body +
                      "# crs: EPSG:4326 (after the data: ignored)\n");
  const auto pts = readTextPoints(path.string(), optionsFor(path, nullptr));
  expectPoints(pts);
  EXPECT_EQ(pts.crs.authorityCode(), "EPSG:32619");
  ASSERT_TRUE(pts.originHint.has_value());
  EXPECT_EQ(pts.originHint->first, 327600.0);
  EXPECT_EQ(pts.originHint->second, 4690400.0);

  // The import puts the vertices in the frame of that origin and says where it came from.
  const auto result = importTin(optionsFor(path, nullptr));
  EXPECT_EQ(result.tin.frame.originX, 327600.0);
  EXPECT_EQ(result.tin.frame.originY, 4690400.0);
  EXPECT_EQ(result.report.at("origin").at("from"), "input");
  EXPECT_EQ(result.report.at("vertices"), 5);
  EXPECT_EQ(result.report.at("crs").at("code"), "EPSG:32619");
  expectValidTin(result.tin, path.string());
}

TEST(ImportText, HeaderNamesAreRecognisedAndCrlfAndByteOrderMarkIgnored) {
  ScratchDir dir;
  const auto path = dir / "excel.csv";
  std::string body =
      "\xEF\xBB\xBF"
      "Easting;Northing;Depth\r\n";
  for (int i = 0; i < 5; ++i)
    body += std::string(kText[3 * i]) + ";" + kText[3 * i + 1] + ";" + kText[3 * i + 2] + "\r\n";
  writeText(path, body);
  const auto pts = readTextPoints(path.string(), optionsFor(path));
  expectPoints(pts);
  EXPECT_EQ(pts.info.at("delimiter"), "semicolon");
}

TEST(ImportText, TextInMemoryReadsAsTheSameTextInAFile) {
  ScratchDir dir;
  const auto path = dir / "soundings.csv";
  const std::string body = "# crs: EPSG:32619\n" + table(",", "x,y,depth");
  writeText(path, body);
  const auto fromFile = readTextPoints(path.string(), optionsFor(path));
  const auto fromText = terrain::parseTextPoints(body, path.string(), optionsFor(path));
  expectPoints(fromText);
  EXPECT_EQ(fromText.info, fromFile.info);
  EXPECT_EQ(fromText.crs.wkt(), fromFile.crs.wkt());
  // A text that is only a byte order mark holds no points, like an empty file.
  EXPECT_THROW(terrain::parseTextPoints("\xEF\xBB", "bom.xyz", ImportOptions{}), ParseError);
}

TEST(ImportText, ColumnIndexOutsideOneToAHundredThousandIsAUsageError) {
  // An index near INT_MAX made the reader's column count overflow an int.
  const std::string body = table(" ", "");
  for (const char* columns : {"1,2,2147483648", "0,1,2", "1,2,100001"}) {
    ImportOptions o;
    o.columns = columns;
    try {
      terrain::parseTextPoints(body, "c.xyz", o);
      FAIL() << columns;
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("in columns should be from 1 to 100000"), std::string::npos) << e.what();
    }
  }
}

TEST(ImportText, ColumnsByHeaderNameAndByIndex) {
  ScratchDir dir;
  // id, depth, north, east, quality: neither the order nor the names afm guesses.
  std::string body = "id,Sounding,NORTH_M,east_m,quality\n";
  for (int i = 0; i < 5; ++i) {
    body += std::to_string(100 + i) + "," + kText[3 * i + 2] + "," + kText[3 * i + 1] + "," + kText[3 * i] + ",good\n";
  }
  const auto named = dir / "named.csv";
  writeText(named, body);

  auto byName = optionsFor(named);
  byName.columns = "East_M,north_m,sounding";  // names match whatever their case
  auto pts = readTextPoints(named.string(), byName);
  expectPoints(pts);
  EXPECT_EQ(pts.info.at("columns"), nlohmann::json({4, 3, 2}));

  auto byIndex = optionsFor(named);
  byIndex.columns = "4,3,2";
  pts = readTextPoints(named.string(), byIndex);
  expectPoints(pts);
  EXPECT_EQ(pts.info.at("columns"), nlohmann::json({4, 3, 2}));

  // Without a header, and with text in the first columns, indices still pick the numbers.
  std::string bare;
  for (int i = 0; i < 5; ++i) {
    bare += std::string("S US5BOSCC ") + kText[3 * i + 2] + " " + kText[3 * i] + " " + kText[3 * i + 1] + "\n";
  }
  const auto headerless = dir / "headerless.txt";
  writeText(headerless, bare);
  auto bareIndex = optionsFor(headerless);
  bareIndex.columns = "4,5,3";
  pts = readTextPoints(headerless.string(), bareIndex);
  expectPoints(pts);

  // Names that the file does not have, or an index below 1, are usage errors naming the file.
  auto unknown = optionsFor(named);
  unknown.columns = "east_m,north_m,depth";
  auto msg = thrownMessage<UsageError>([&] { (void)readTextPoints(named.string(), unknown); });
  EXPECT_NE(msg.find(named.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("'depth'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sounding"), std::string::npos) << "should list the columns: " << msg;

  const auto numbers = dir / "numbers.xyz";
  writeText(numbers, table(" ", ""));
  auto noHeader = optionsFor(numbers);
  noHeader.columns = "x,y,z";
  msg = thrownMessage<UsageError>([&] { (void)readTextPoints(numbers.string(), noHeader); });
  EXPECT_NE(msg.find(numbers.string() + " has no header line"), std::string::npos) << msg;

  auto zero = optionsFor(headerless);
  zero.columns = "0,1,2";
  msg = thrownMessage<UsageError>([&] { (void)readTextPoints(headerless.string(), zero); });
  EXPECT_NE(msg.find("column index 0"), std::string::npos) << msg;

  auto two = optionsFor(headerless);
  two.columns = "1,2";
  msg = thrownMessage<UsageError>([&] { (void)readTextPoints(headerless.string(), two); });
  EXPECT_NE(msg.find("value of columns is '1,2'"), std::string::npos) << msg;
}

TEST(ImportText, HeaderWithoutRecognisedNamesIsAParseErrorNamingFileAndLine) {
  ScratchDir dir;
  const auto path = dir / "odd-header.csv";
  writeText(path, "# comment\nfoo,bar,baz\n1,2,3\n");
  const auto msg = thrownMessage<ParseError>([&] { (void)readTextPoints(path.string(), optionsFor(path)); });
  EXPECT_NE(msg.find(path.string() + ":2:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("choose the columns with columns x,y,z"), std::string::npos) << msg;
}

TEST(ImportText, ElevationsAreNegatedWithZPositiveUp) {
  ScratchDir dir;
  const auto path = dir / "elevations.xyz";
  std::string body;
  for (int i = 0; i < 5; ++i)
    body += std::string(kText[3 * i]) + " " + kText[3 * i + 1] + " -" + kText[3 * i + 2] + "\n";
  writeText(path, body);
  auto o = optionsFor(path);
  o.zPositive = terrain::ZPositive::Up;
  const auto pts = readTextPoints(path.string(), o);
  expectPoints(pts);
  EXPECT_EQ(pts.info.at("z_positive"), "up");
}

TEST(ImportText, SkipBadLinesCountsMalformedAndNonFiniteLines) {
  ScratchDir dir;
  const auto path = dir / "dirty.xyz";
  const std::string good = table(" ", "");
  // Lines 1-2 good, 3 malformed, 4 good, 5 two columns, 6 NaN depth, 7 inf, 8-10 good.
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < good.size();) {
    const auto end = good.find('\n', start);
    lines.push_back(good.substr(start, end - start));
    start = end + 1;
  }
  const std::string text = lines[0] + "\n" + lines[1] + "\n1 2 three\n" + lines[2] + "\n5 6\n7 8 nan\n9 10 -inf\n" +
                           lines[3] + "\n" + lines[4] + "\n";
  writeText(path, text);

  const auto msg = thrownMessage<ParseError>([&] { (void)readTextPoints(path.string(), optionsFor(path)); });
  EXPECT_EQ(msg, path.string() + ":3: z value 'three' is not a number");

  auto o = optionsFor(path);
  o.skipBadLines = true;
  const auto pts = readTextPoints(path.string(), o);
  expectPoints(pts);
  EXPECT_EQ(pts.info.at("rejected").at("malformed_lines"), 2);
  EXPECT_EQ(pts.info.at("rejected").at("non_finite"), 2);
  EXPECT_EQ(pts.info.at("first_rejected"), path.string() + ":3: z value 'three' is not a number");

  // The counts travel into the import report and the TIN is built from the good lines.
  const auto result = importTin(o);
  EXPECT_EQ(result.report.at("inputs")[0].at("rejected").at("malformed_lines"), 2);
  EXPECT_EQ(result.report.at("points"), 5);
  expectValidTin(result.tin, path.string());
}

//! Sets a locale for the test's duration and restores the previous one.
class LocaleGuard {
 public:
  explicit LocaleGuard(const char* name) {
    const char* old = std::setlocale(LC_ALL, nullptr);
    previous_ = old != nullptr ? old : "C";
    ok_ = std::setlocale(LC_ALL, name) != nullptr;
  }
  ~LocaleGuard() { std::setlocale(LC_ALL, previous_.c_str()); }
  LocaleGuard(const LocaleGuard&) = delete;
  LocaleGuard& operator=(const LocaleGuard&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  std::string previous_;
  bool ok_ = false;
};

TEST(ImportText, NumbersParseTheSameUnderAGermanLocale) {
  ScratchDir dir;
  const auto path = dir / "points.csv";
  writeText(path, "# crs: EPSG:32619\n" + table(",", "x,y,z"));
  auto o = optionsFor(path, nullptr);
  o.maxEdgeM = 100.0;
  const auto inC = importTin(o);
  std::string cMessage;
  {
    auto bad = o;
    bad.maxEdgeM = -1.5;
    cMessage = thrownMessage<UsageError>([&] { (void)importTin(bad); });
  }

  LocaleGuard german("de_DE.UTF-8");
  if (!german.ok()) GTEST_SKIP() << "the de_DE.UTF-8 locale is not installed";
  ASSERT_STREQ(std::localeconv()->decimal_point, ",");

  const auto pts = readTextPoints(path.string(), o);
  expectPoints(pts);
  const auto inDe = importTin(o);
  EXPECT_EQ(inDe.report.dump(), inC.report.dump());
  ASSERT_EQ(inDe.tin.vertices.size(), inC.tin.vertices.size());
  for (std::size_t i = 0; i < inC.tin.vertices.size(); ++i) {
    EXPECT_EQ(inDe.tin.vertices[i].north, inC.tin.vertices[i].north);
    EXPECT_EQ(inDe.tin.vertices[i].east, inC.tin.vertices[i].east);
    EXPECT_EQ(inDe.tin.vertices[i].depth, inC.tin.vertices[i].depth);
  }
  EXPECT_EQ(inDe.tin.triangles, inC.tin.triangles);
  EXPECT_EQ(inDe.tin.metadata, inC.tin.metadata);

  // Messages print numbers with a decimal point too.
  auto bad = o;
  bad.maxEdgeM = -1.5;
  const auto deMessage = thrownMessage<UsageError>([&] { (void)importTin(bad); });
  EXPECT_EQ(deMessage, cMessage);
  EXPECT_EQ(deMessage, "value of max_edge_m is -1.5, but should be > 0");

  // And a decimal comma is still an error, even where the locale writes numbers that way.
  const auto comma = dir / "comma.xyz";
  writeText(comma, "327600 4690400 3,5\n327610 4690400 4\n327600 4690410 5\n");
  const auto msg = thrownMessage<ParseError>([&] { (void)readTextPoints(comma.string(), optionsFor(comma)); });
  EXPECT_NE(msg.find(comma.string() + ":1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("decimal comma"), std::string::npos) << msg;
}

}  // namespace
}  // namespace afm::test
