// Whether a truth TIN is the one a run was simulated over: CRS, origin and file hash against
// summary.json, the refusal and its warning, and the terrain hash a run's recon records.
#include "afm/analysis/TruthCheck.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "TestSupport.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::analysis {
namespace {

namespace fs = std::filesystem;

class TruthCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("afm-truthcheck-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    tinPath_ = dir_ / "basin.afmtin";
    test::writeFile(tinPath_, "the bytes of a TIN");
    tin_.frame.crs = geo::Crs::fromUserText("EPSG:32619", "test");
    tin_.frame.originX = 327600;
    tin_.frame.originY = 4690400;
    run_.dir = dir_ / "run";
    run_.frame = tin_.frame;
    run_.summary["terrain"] = {{"path", "basin.afmtin"}, {"hash", hashFile(tinPath_)}};
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_, tinPath_;
  terrain::Tin tin_;
  io::RunDirectory run_;
};

TEST_F(TruthCheck, TheRunsOwnTinMatches) {
  EXPECT_FALSE(truthMismatch(run_, tinPath_, tin_));
  EXPECT_EQ(refuseOtherTruth(truthMismatch(run_, tinPath_, tin_), "basin.afmtin", "run", false), "");
}

TEST_F(TruthCheck, AnotherCrsOriginOrFileIsAMismatch) {
  terrain::Tin other = tin_;
  other.frame.crs = geo::Crs::fromUserText("EPSG:32615", "test");
  auto m = truthMismatch(run_, tinPath_, other);
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, "it is in WGS 84 / UTM zone 15N, the run in WGS 84 / UTM zone 19N");

  other = tin_;
  other.frame.originX += 100;
  m = truthMismatch(run_, tinPath_, other);
  ASSERT_TRUE(m);
  EXPECT_EQ(*m, "its origin is (327700.000, 4690400.000), the run's (327600.000, 4690400.000)");

  const fs::path otherFile = dir_ / "other.afmtin";
  test::writeFile(otherFile, "the bytes of another TIN");
  m = truthMismatch(run_, otherFile, tin_);
  ASSERT_TRUE(m);
  EXPECT_EQ(*m,
            "its hash is " + hashFile(otherFile) + ", the run's terrain ('basin.afmtin') has " + hashFile(tinPath_));

  // A summary without a hash is judged by CRS and origin alone.
  run_.summary.erase("terrain");
  EXPECT_FALSE(truthMismatch(run_, otherFile, tin_));
}

TEST_F(TruthCheck, AVerticalDatumAloneIsNoMismatch) {
  terrain::Tin compound = tin_;
  compound.frame.crs = geo::Crs::fromUserText("EPSG:32619+5866", "test");
  ASSERT_EQ(compound.frame.crs.verticalName(), "MLLW depth");
  EXPECT_FALSE(truthMismatch(run_, tinPath_, compound));
}

TEST_F(TruthCheck, TheRefusalIsAUsageErrorUnlessAllowed) {
  const std::optional<std::string> why = std::string("its hash is x, the run's terrain has y");
  try {
    refuseOtherTruth(why, "other.afmtin", "runs/a", false);
    FAIL() << "no refusal";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "truth 'other.afmtin' is not the TIN the run runs/a was simulated over: its hash is x, the run's "
                 "terrain has y; give that TIN, or allow_other_truth to use this one anyway");
  }
  EXPECT_EQ(renderOptions(refuseOtherTruth(why, "other.afmtin", "runs/a", true)),
            "truth 'other.afmtin' is not the TIN the run runs/a was simulated over: its hash is x, the run's "
            "terrain has y");
}

TEST_F(TruthCheck, AReconRecordsItsRunsTerrainHash) {
  const std::string hash = hashFile(tinPath_);
  const std::string d = describeRunTerrain("runs/a", hash);
  EXPECT_EQ(terrainHashInDescription(d), hash);
  EXPECT_EQ(terrainHashInDescription("isobaths of a TIN"), "");
  for (const std::string ext : {".gpkg", ".geojson"}) {
    const fs::path recon = dir_ / ("recon" + ext);
    geo::writeLineLayer(recon, tin_.frame.crs, "isobaths", {{"level", geo::FieldDef::Type::Real}},
                        {{{{0, 0}, {1, 1}}, {{7, {}}}}}, d);
    EXPECT_EQ(geo::layerDescription(recon.string()), d) << ext;
    EXPECT_FALSE(reconTruthMismatch(recon.string(), tinPath_)) << ext;
    const fs::path otherFile = dir_ / "other.afmtin";
    terrain::Tin other = tin_;
    other.frame.originX += 1;
    terrain::writeTin(otherFile, other);
    const auto m = reconTruthMismatch(recon.string(), otherFile);
    ASSERT_TRUE(m) << ext;
    EXPECT_EQ(*m, "its hash is " + hashFile(otherFile) + ", the run's terrain has " + hash);
    // Bytes that are no TIN at all are said to be so, not taken for another TIN.
    const fs::path notTin = dir_ / "not.afmtin";
    test::writeFile(notTin, "the bytes of no TIN");
    EXPECT_THROW((void)reconTruthMismatch(recon.string(), notTin), ParseError) << ext;
    // A truth that is a vector file is not a TIN to check.
    EXPECT_FALSE(reconTruthMismatch(recon.string(), recon)) << ext;
  }
}

}  // namespace
}  // namespace afm::analysis
