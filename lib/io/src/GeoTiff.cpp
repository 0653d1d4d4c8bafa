#include "afm/io/GeoTiff.hpp"

#include <cpl_string.h>
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/geo/Gdal.hpp"

namespace afm::io {
namespace {

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

//! Owns a GDAL option list (CSLSetNameValue's char**).
class Options {
 public:
  Options() = default;
  ~Options() { CSLDestroy(list_); }
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  void set(const char* key, const std::string& value) { list_ = CSLSetNameValue(list_, key, value.c_str()); }
  [[nodiscard]] char** get() const { return list_; }

 private:
  char** list_ = nullptr;
};

std::string gdalMessage() {
  std::string e = geo::takeGdalError();
  return e.empty() ? std::string("GDAL reported no reason") : e;
}

//! Converts one value to the UInt16 sample stored for it.
std::uint16_t toUInt16(double v, double nodata) {
  if (!std::isfinite(v)) v = nodata;  // no infinity saturates to 0 or 65535 as if it were data
  v = std::clamp(std::round(v), 0.0, 65535.0);
  return static_cast<std::uint16_t>(v);
}

//! Fills `ds` (rows × cols, one band): georeferencing, nodata, values flipped north-up, metadata.
void fill(GDALDataset& ds, const std::filesystem::path& path, const mapping::GridSpec& grid,
          const std::vector<double>& values, const geo::LocalFrame& frame, const RasterMeta& meta) {
  std::array<double, 6> gt{frame.toX(grid.westM), grid.cellM, 0.0, frame.toY(grid.northM()), 0.0, -grid.cellM};
  if (ds.SetGeoTransform(gt.data()) != CE_None) {
    throw IoError("cannot set the georeferencing of '" + path.string() + "': " + gdalMessage());
  }
  if (!frame.crs.empty()) {
    OGRSpatialReference srs;
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (srs.importFromWkt(frame.crs.wkt().c_str()) != OGRERR_NONE) {
      throw CrsError("GDAL cannot read the CRS '" + frame.crs.name() + "' to write '" + path.string() + "'");
    }
    if (ds.SetSpatialRef(&srs) != CE_None) {
      throw IoError("cannot set the CRS of '" + path.string() + "': " + gdalMessage());
    }
  }
  GDALRasterBand* band = ds.GetRasterBand(1);
  if (band->SetNoDataValue(meta.nodata) != CE_None) {
    throw IoError("cannot set the nodata value of '" + path.string() + "': " + gdalMessage());
  }
  band->SetDescription(meta.description.empty() ? meta.layerName.c_str() : meta.description.c_str());
  if (!meta.unit.empty() && band->SetUnitType(meta.unit.c_str()) != CE_None) {
    throw IoError("cannot set the unit of '" + path.string() + "': " + gdalMessage());
  }

  const std::size_t cols = static_cast<std::size_t>(grid.cols);
  const std::size_t rows = static_cast<std::size_t>(grid.rows);
  CPLErr err = CE_None;
  if (meta.type == RasterType::Float32) {
    std::vector<float> buf(rows * cols);
    const auto nodata = static_cast<float>(meta.nodata);
    for (std::size_t i = 0; i < rows; ++i) {
      const std::size_t src = (rows - 1 - i) * cols;  // raster row i = grid row rows-1-i
      for (std::size_t j = 0; j < cols; ++j) {
        const double v = values[src + j];
        // NaN, an infinity, or a value beyond float's range (which would become one): nodata.
        const bool fits = std::isfinite(v) && std::abs(v) <= static_cast<double>(std::numeric_limits<float>::max());
        buf[i * cols + j] = fits ? static_cast<float>(v) : nodata;
      }
    }
    err = band->RasterIO(GF_Write, 0, 0, grid.cols, grid.rows, buf.data(), grid.cols, grid.rows, GDT_Float32, 0, 0,
                         nullptr);
  } else {
    std::vector<std::uint16_t> buf(rows * cols);
    for (std::size_t i = 0; i < rows; ++i) {
      const std::size_t src = (rows - 1 - i) * cols;
      for (std::size_t j = 0; j < cols; ++j) buf[i * cols + j] = toUInt16(values[src + j], meta.nodata);
    }
    err = band->RasterIO(GF_Write, 0, 0, grid.cols, grid.rows, buf.data(), grid.cols, grid.rows, GDT_UInt16, 0, 0,
                         nullptr);
  }
  if (err != CE_None) throw IoError("cannot write the values of '" + path.string() + "': " + gdalMessage());

  if (!meta.layerName.empty()) ds.SetMetadataItem("LAYER", meta.layerName.c_str());
  for (const auto& [key, value] : meta.tags) {
    if (key.empty()) continue;
    if (ds.SetMetadataItem(key.c_str(), value.c_str()) != CE_None) {
      throw IoError("cannot set the metadata item '" + key + "' of '" + path.string() + "': " + gdalMessage());
    }
  }
}

GDALDriver* driverOrThrow(const char* name) {
  GDALDriver* d = GetGDALDriverManager()->GetDriverByName(name);
  if (d == nullptr) throw IoError(std::string("GDAL has no ") + name + " driver on this machine");
  return d;
}

}  // namespace

std::string depthBandDescription(const std::string& what, const geo::Crs& crs) {
  std::string datum = crs.verticalName();
  for (const std::string suffix : {" depth", " height"}) {
    if (datum.size() > suffix.size() && datum.compare(datum.size() - suffix.size(), suffix.size(), suffix) == 0) {
      datum.erase(datum.size() - suffix.size());
    }
  }
  if (datum.empty()) return what + " below the survey's datum, metres, positive down";
  return what + ", metres, positive down, below " + datum;
}

void writeGridGeoTiff(const std::filesystem::path& path, const mapping::GridSpec& grid,
                      const std::vector<double>& values, const geo::LocalFrame& frame, const RasterMeta& meta) {
  if (grid.rows <= 0 || grid.cols <= 0 || !(grid.cellM > 0)) {
    throw Error("writeGridGeoTiff('" + path.string() + "'): the grid is empty or has no cell size");
  }
  if (values.size() != grid.cellCount()) {
    throw Error("writeGridGeoTiff('" + path.string() + "'): " + std::to_string(values.size()) +
                " values for a grid of " + std::to_string(grid.cellCount()) + " cells");
  }
  if (meta.type == RasterType::UInt16 &&
      !(meta.nodata >= 0 && meta.nodata <= 65535 && std::floor(meta.nodata) == meta.nodata)) {
    throw UsageError("cannot write '" + path.string() + "': the nodata value " + formatDouble(meta.nodata) +
                     " does not fit a 16-bit unsigned raster; use an integer from 0 to 65535");
  }
  geo::ensureGdal();
  (void)geo::takeGdalError();
  (void)geo::takeGdalWarnings();

  const GDALDataType type = meta.type == RasterType::Float32 ? GDT_Float32 : GDT_UInt16;
  const bool isFloat = meta.type == RasterType::Float32;
  AtomicOutput out(path);  // throws IoError naming `path` when its directory is missing
  const std::string temp = out.tempPath().string();
  // Removes a sidecar GDAL may have written beside the temporary file if writing fails.
  struct AuxGuard {
    std::filesystem::path aux;
    ~AuxGuard() {
      std::error_code ec;
      std::filesystem::remove(aux, ec);
    }
  } auxGuard{temp + ".aux.xml"};

  if (meta.cog) {
    GDALDriver* mem = driverOrThrow("MEM");
    GDALDriver* cog = driverOrThrow("COG");
    DatasetPtr src(mem->Create("", grid.cols, grid.rows, 1, type, nullptr));
    if (!src) throw IoError("cannot prepare '" + path.string() + "' in memory: " + gdalMessage());
    fill(*src, path, grid, values, frame, meta);
    Options opts;
    opts.set("COMPRESS", "DEFLATE");
    opts.set("PREDICTOR", isFloat ? "FLOATING_POINT" : "STANDARD");
    opts.set("BLOCKSIZE", "256");
    opts.set("OVERVIEWS", "AUTO");
    opts.set("RESAMPLING", isFloat ? "AVERAGE" : "NEAREST");
    DatasetPtr dst(cog->CreateCopy(temp.c_str(), src.get(), FALSE, opts.get(), nullptr, nullptr));
    if (!dst) throw IoError("cannot write '" + path.string() + "': " + gdalMessage());
    dst.reset();
  } else {
    GDALDriver* gtiff = driverOrThrow("GTiff");
    Options opts;
    opts.set("COMPRESS", "DEFLATE");
    opts.set("PREDICTOR", isFloat ? "3" : "2");
    opts.set("TILED", "YES");
    opts.set("BLOCKXSIZE", "256");
    opts.set("BLOCKYSIZE", "256");
    DatasetPtr dst(gtiff->Create(temp.c_str(), grid.cols, grid.rows, 1, type, opts.get()));
    if (!dst) throw IoError("cannot create '" + path.string() + "': " + gdalMessage());
    fill(*dst, path, grid, values, frame, meta);
    dst.reset();  // flushes and closes
  }
  if (std::string e = geo::takeGdalError(); !e.empty()) {
    throw IoError("cannot finish writing '" + path.string() +
                  "' (is the disk full, or the folder not writable?): " + e);
  }
  out.commit();
  // GDAL keeps in a PAM sidecar what the TIFF cannot hold; it follows the file to its name,
  // and a sidecar of an earlier file of that name must not describe this one.
  std::error_code ec;
  const std::filesystem::path& aux = auxGuard.aux;
  const std::filesystem::path targetAux = path.string() + ".aux.xml";
  if (std::filesystem::exists(aux, ec)) {
    std::filesystem::rename(aux, targetAux, ec);
    if (ec) throw IoError("cannot move the sidecar of '" + path.string() + "' into place: " + ec.message());
  } else {
    std::filesystem::remove(targetAux, ec);
  }
}

}  // namespace afm::io
