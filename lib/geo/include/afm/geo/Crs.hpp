#pragma once
//! Coordinate reference systems (PROJ) and the local horizontal frame.
//! A local frame is a projected CRS plus an origin: east = X - X0, north = Y - Y0.

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace afm::geo {

//! A CRS held as WKT2; empty when unknown. Throws afm::CrsError.
class Crs {
 public:
  Crs() = default;
  //! From what a user types: "EPSG:32619", a WKT string, a PROJ string, or a file holding WKT.
  //! `what` names the option or file for the error message.
  static Crs fromUserText(const std::string& text, const std::string& what);
  //! From WKT as GDAL or PROJ writes it.
  static Crs fromWkt(const std::string& wkt, const std::string& what);
  //! WGS 84 / UTM zone of a longitude and latitude (EPSG:326zz north, 327zz south).
  static Crs utmFor(double lonDeg, double latDeg);

  [[nodiscard]] bool empty() const noexcept { return wkt_.empty(); }
  [[nodiscard]] const std::string& wkt() const noexcept { return wkt_; }
  [[nodiscard]] bool isGeographic() const noexcept { return geographic_; }
  [[nodiscard]] bool isProjected() const noexcept { return projected_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  //! "EPSG:32619" when the CRS carries or is identified with an EPSG code, else "".
  [[nodiscard]] const std::string& authorityCode() const noexcept { return code_; }
  //! The horizontal part of a compound or bound CRS (BAG: UTM 19N + MLLW gives UTM 19N).
  [[nodiscard]] Crs horizontal() const;
  //! The vertical part's name when the CRS is compound ("MLLW depth"), else "".
  [[nodiscard]] const std::string& verticalName() const noexcept { return vertical_; }
  //! This CRS's horizontal part compounded with the vertical part of `source` ("WGS 84 /
  //! UTM zone 19N + MLLW depth"); this CRS itself when `source` has no vertical part.
  [[nodiscard]] Crs withVerticalOf(const Crs& source) const;
  //! Whether two CRSs are the same (equivalent, ignoring metadata).
  [[nodiscard]] bool equivalentTo(const Crs& other) const;

 private:
  std::string wkt_;
  std::string name_;
  std::string code_;
  std::string vertical_;
  bool geographic_ = false;
  bool projected_ = false;
};

//! Transforms coordinates between two CRSs in GIS axis order (x = longitude or easting,
//! y = latitude or northing), in batches, between their horizontal parts (a compound CRS's
//! vertical datum leaves the depths alone). Throws afm::CrsError.
class Transformer {
 public:
  Transformer(const Crs& source, const Crs& target);
  ~Transformer();
  Transformer(Transformer&&) noexcept;
  Transformer& operator=(Transformer&&) noexcept;

  //! Transforms in place; `what` names the input for the error when a point fails.
  void transform(std::vector<double>& x, std::vector<double>& y, const std::string& what) const;
  [[nodiscard]] bool isIdentity() const noexcept { return impl_ == nullptr; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! A local horizontal frame: a projected CRS and an origin in its coordinates.
struct LocalFrame {
  Crs crs;
  double originX = 0;  //!< easting of the origin, CRS units (m)
  double originY = 0;  //!< northing of the origin, CRS units (m)
  [[nodiscard]] double toEast(double x) const { return x - originX; }
  [[nodiscard]] double toNorth(double y) const { return y - originY; }
  [[nodiscard]] double toX(double east) const { return east + originX; }
  [[nodiscard]] double toY(double north) const { return north + originY; }
};

}  // namespace afm::geo
