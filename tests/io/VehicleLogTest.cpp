// readVehicleLog and writeVehicleLog: columns found by name in any order, the three ways of
// giving a position, and every malformed log refused naming the file, line and column.
#include "afm/io/VehicleLog.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"

namespace afm::io {
namespace {

using test::messageOf;
using test::ScratchDir;
using test::writeFile;

TEST(VehicleLog, ReadsColumnsByNameInAnyOrderCaseIgnored) {
  ScratchDir dir;
  const auto p = dir / "log.csv";
  writeFile(p,
            "Speed_MPS,t,note,EAST,north,depth_m,altitude_m,heading_deg\r\n"
            "1.5,10.0,start,20.5,-3.25,1.5,6.0,90\r\n"
            "\n"
            "1.4,10.2,,21.0,-3.25,1.6,,91.5\r\n");
  const VehicleLog log = readVehicleLog(p);
  EXPECT_EQ(log.position, LogPosition::Local);
  EXPECT_FALSE(log.hasFilteredDepth);
  EXPECT_FALSE(log.hasPitch);
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(log.rows[0].t, 10.0);
  EXPECT_DOUBLE_EQ(log.rows[0].x, 20.5);   // east
  EXPECT_DOUBLE_EQ(log.rows[0].y, -3.25);  // north
  EXPECT_DOUBLE_EQ(log.rows[0].speedMps, 1.5);
  EXPECT_DOUBLE_EQ(log.rows[0].headingDeg, 90);
  EXPECT_DOUBLE_EQ(log.rows[0].depthM, 1.5);
  EXPECT_DOUBLE_EQ(log.rows[0].altitudeM, 6.0);
  EXPECT_DOUBLE_EQ(log.rows[0].pitchDeg, 0);
  EXPECT_TRUE(std::isnan(log.rows[1].altitudeM));  // an empty altitude: no return
  EXPECT_TRUE(std::isnan(log.rows[1].filteredDepthM));
}

TEST(VehicleLog, GeographicAndProjectedPositionsAndOptionalColumns) {
  ScratchDir dir;
  writeFile(dir / "ll.csv",
            "t,lat,lon,heading_deg,speed_mps,depth_m,altitude_m,filtered_depth_m,pitch_deg\n"
            "0,49.6886,-93.6899,0,1,0,2.5,2.5,-1.5\n");
  const VehicleLog ll = readVehicleLog(dir / "ll.csv");
  EXPECT_EQ(ll.position, LogPosition::Geographic);
  EXPECT_TRUE(ll.hasFilteredDepth);
  EXPECT_TRUE(ll.hasPitch);
  EXPECT_DOUBLE_EQ(ll.rows[0].x, -93.6899);
  EXPECT_DOUBLE_EQ(ll.rows[0].y, 49.6886);
  EXPECT_DOUBLE_EQ(ll.rows[0].filteredDepthM, 2.5);
  EXPECT_DOUBLE_EQ(ll.rows[0].pitchDeg, -1.5);
  writeFile(dir / "xy.csv", "t,x,y,heading_deg,speed_mps,depth_m,altitude_m\n0,327600,4690400,0,1,0,2\n");
  const VehicleLog xy = readVehicleLog(dir / "xy.csv");
  EXPECT_EQ(xy.position, LogPosition::Projected);
  EXPECT_DOUBLE_EQ(xy.rows[0].x, 327600);
  EXPECT_DOUBLE_EQ(xy.rows[0].y, 4690400);
}

TEST(VehicleLog, WrittenLogReadsBackTheSame) {
  ScratchDir dir;
  VehicleLog log;
  log.position = LogPosition::Geographic;
  log.hasFilteredDepth = true;
  log.hasPitch = true;
  log.rows.push_back({0.2, -93.123456789, 49.987654321, 359.5, 1.25, 1.5, 4.25, 5.75, 2.5});
  log.rows.push_back({0.4, -93.1234568, 49.9876544, 0.5, 1.3, 1.5, std::nan(""), 5.75, -0.5});
  writeVehicleLog(dir / "out.csv", log);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"out.csv"});  // no temporary left behind
  const VehicleLog back = readVehicleLog(dir / "out.csv");
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.position, LogPosition::Geographic);
  EXPECT_TRUE(back.hasFilteredDepth);
  EXPECT_TRUE(back.hasPitch);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(back.rows[i].x, log.rows[i].x, 1e-9);
    EXPECT_NEAR(back.rows[i].y, log.rows[i].y, 1e-9);
    EXPECT_DOUBLE_EQ(back.rows[i].t, log.rows[i].t);
    EXPECT_DOUBLE_EQ(back.rows[i].headingDeg, log.rows[i].headingDeg);
    EXPECT_DOUBLE_EQ(back.rows[i].filteredDepthM, log.rows[i].filteredDepthM);
    EXPECT_DOUBLE_EQ(back.rows[i].pitchDeg, log.rows[i].pitchDeg);
  }
  EXPECT_TRUE(std::isnan(back.rows[1].altitudeM));
  // Local logs keep north before east in the header, and read back to the millimetre.
  log.position = LogPosition::Local;
  log.rows = {{1, 20.0004, -5.5, 10, 1, 2, 3, 4, 0}};
  writeVehicleLog(dir / "local.csv", log);
  EXPECT_EQ(readFile(dir / "local.csv").substr(0, 14), "t,north,east,h");
  const VehicleLog local = readVehicleLog(dir / "local.csv");
  EXPECT_DOUBLE_EQ(local.rows[0].x, 20.0);
  EXPECT_DOUBLE_EQ(local.rows[0].y, -5.5);
}

class VehicleLogErrors : public ::testing::Test {
 protected:
  std::string error(const std::string& text) {
    writeFile(dir_ / "bad.csv", text);
    const std::string m = messageOf([&] { readVehicleLog(dir_ / "bad.csv"); });
    const std::string prefix = (dir_ / "bad.csv").string();
    return m.starts_with(prefix) ? "LOG" + m.substr(prefix.size()) : m;
  }
  ScratchDir dir_;
};

constexpr const char* kNeeds =
    "a vehicle log needs t, north and east (or lon and lat, or x and y), heading_deg, speed_mps, depth_m and "
    "altitude_m (docs/formats.md, \"Vehicle log\")";

TEST_F(VehicleLogErrors, MissingColumn) {
  EXPECT_EQ(error("t,north,east,heading_deg,depth_m,altitude_m\n0,0,0,0,0,1\n"),
            std::string("LOG:1: the header has no column 'speed_mps'; ") + kNeeds);
  EXPECT_EQ(error("t,heading_deg,speed_mps,depth_m,altitude_m\n0,0,1,0,1\n"),
            std::string("LOG:1: the header has no column 'north'; ") + kNeeds);
  EXPECT_EQ(error("t,north,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,1,0,1\n"),
            std::string("LOG:1: the header has no column 'east'; ") + kNeeds);
  EXPECT_EQ(error("t,lat,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,1,0,1\n"),
            std::string("LOG:1: the header has no column 'lon'; ") + kNeeds);
}

TEST_F(VehicleLogErrors, MalformedNumberNamesFileLineAndColumn) {
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,0,1,0,1\n1,0,1,0,fast,0,1\n"),
            "LOG:3: column 'speed_mps' is 'fast', which is not a number");
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,nan,1,0,1\n"),
            "LOG:2: column 'heading_deg' is 'nan', which is not a finite number");
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,0,1,,1\n"),
            "LOG:2: column 'depth_m' is '', which is not a number");
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,0,1,0,x\n"),
            "LOG:2: column 'altitude_m' is 'x', which is not a number (leave it empty for a ping without a return)");
}

TEST_F(VehicleLogErrors, TimeGoingBackwards) {
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n"
                  "10,0,0,0,1,0,1\n10,0,1,0,1,0,1\n\n9.5,0,2,0,1,0,1\n"),
            "LOG:5: t is 9.5 s, earlier than 10 s on line 3: the log's time goes backwards; sort it by time, or split "
            "it into logs of one mission");
}

TEST_F(VehicleLogErrors, OtherMalformedLogs) {
  EXPECT_EQ(error(""), std::string("LOG is empty; it should start with a header line (") + kNeeds + ")");
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n"),
            "LOG has a header but no rows; a vehicle log needs at least one row");
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,0,1,0\n"),
            "LOG:2: 6 fields, but the header names 7");
  EXPECT_EQ(error("t,north,east,T,heading_deg,speed_mps,depth_m,altitude_m\n"),
            "LOG:1: the header names the column 't' twice; give each column once");
  EXPECT_EQ(error("t,north,east,lon,lat,heading_deg,speed_mps,depth_m,altitude_m\n"),
            "LOG:1: the header gives the position twice (north/east, lon/lat, x/y: give one pair)");
  EXPECT_EQ(error("t,north,east,heading_deg,speed_mps,depth_m,altitude_m\n0,0,0,0,1,0,-0.5\n"),
            "LOG:2: altitude_m is -0.5, but should be at least 0 m (the height above the bottom; empty for no return)");
  // A position off the globe is refused at its line, before any projection.
  EXPECT_EQ(error("t,lon,lat,heading_deg,speed_mps,depth_m,altitude_m\n0,-71,42,0,1,0,2\n1,42,-171,0,1,0,2\n"),
            "LOG:3: lat is -171, but a latitude lies within -90 to 90 degrees; are the lon and lat columns swapped?");
  EXPECT_EQ(error("t,lon,lat,heading_deg,speed_mps,depth_m,altitude_m\n0,400,42,0,1,0,2\n"),
            "LOG:2: lon is 400, but a longitude lies within -180 to 360 degrees");
  EXPECT_EQ(messageOf([&] { readVehicleLog(dir_ / "none.csv"); }).find("cannot"), 0u);
}

}  // namespace
}  // namespace afm::io
