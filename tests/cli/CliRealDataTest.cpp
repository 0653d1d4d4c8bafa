// The bundled real surveys through the command line: import, then isobaths that open in
// GDAL with the right CRS and lie where the survey is on the globe.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <memory>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {

struct Place {
  const char* name;
  std::string importArgs;
  const char* levels;
  int epsg;
  double lat, lon;  // a point inside the survey
  double toleranceDeg;
};

class CliRealData : public ::testing::TestWithParam<Place> {};

TEST_P(CliRealData, IsobathsOpenWithTheRightCrsAtTheRightPlace) {
  const Place& p = GetParam();
  ScratchDir dir;
  auto r = runAfm(dir.path(), "import", "import " + p.importArgs + " -o t.afmtin", dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  r = runAfm(dir.path(), "contour", std::string("contour t.afmtin --levels ") + p.levels + " -o iso.gpkg", dir.path());
  ASSERT_EQ(r.code, 0) << r.err;

  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open((dir / "iso.gpkg").c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayerByName("isobaths");
  ASSERT_NE(layer, nullptr);
  ASSERT_GT(layer->GetFeatureCount(), 0);
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  // The horizontal CRS (the Portsmouth BAG's is compound with its vertical datum, MLLW depth).
  ASSERT_NE(srs->GetAuthorityCode("PROJCS"), nullptr);
  EXPECT_EQ(std::atoi(srs->GetAuthorityCode("PROJCS")), p.epsg);

  // The centre of the isobaths' extent, in latitude and longitude, is at the survey.
  OGREnvelope env;
  ASSERT_EQ(layer->GetExtent(&env), OGRERR_NONE);
  OGRSpatialReference wgs84;
  wgs84.importFromEPSG(4326);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(srs, &wgs84));
  ASSERT_TRUE(ct);
  double x = (env.MinX + env.MaxX) / 2, y = (env.MinY + env.MaxY) / 2;
  ASSERT_TRUE(ct->Transform(1, &x, &y));
  EXPECT_NEAR(y, p.lat, p.toleranceDeg) << p.name;
  EXPECT_NEAR(x, p.lon, p.toleranceDeg) << p.name;
}

std::string data(const std::string& rel) {
  return shellQuote((dataDir() / rel).string());
}

INSTANTIATE_TEST_SUITE_P(
    Surveys, CliRealData,
    ::testing::Values(Place{"Portsmouth", data("portsmouth_harbor_sh2007/sh2007.bag") + " --max-edge-m 1.5", "12,15",
                            32619, 43.07, -70.71, 0.02},
                      Place{"Boston",
                            data("boston_harbor_enc/boston_harbor_enc_points_utm19n.xyz") +
                                " --s-srs EPSG:32619 --clip " +
                                data("boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg") + ":DEPARE --clip " +
                                data("boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg") + ":DRGARE --exclude " +
                                data("boston_harbor_enc/boston_harbor_enc_layers_utm19n.gpkg") + ":LNDARE",
                            "5,10", 32619, 42.36, -71.03, 0.08},
                      // The S-57 cell itself: soundings and depth contours read through OGR (geographic, so
                      // the working CRS becomes the UTM zone of the data, 19N).
                      Place{"BostonEnc",
                            data("boston_harbor_enc/ENC_ROOT/US5BOSCC/US5BOSCC.000") + ":SOUNDG " +
                                data("boston_harbor_enc/ENC_ROOT/US5BOSCC/US5BOSCC.000") + ":DEPCNT --max-edge-m 400",
                            "5", 32619, 42.36, -71.05, 0.08},
                      Place{"Lake227",
                            data("ela_lake227/227_LA.csv") + " --s-srs EPSG:4326 --z-positive up --max-edge-m 60",
                            "4,8", 32615, 49.688, -93.689, 0.01}),
    [](const ::testing::TestParamInfo<Place>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace afm::test
