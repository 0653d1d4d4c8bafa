#include "afm/geo/Crs.hpp"

#include <proj.h>
#include <proj_experimental.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "afm/core/Error.hpp"
#include "afm/core/Option.hpp"

namespace afm::geo {
namespace {

//! One PROJ context per thread, created on first use.
PJ_CONTEXT* context() {
  struct Holder {
    PJ_CONTEXT* ctx = proj_context_create();
    Holder() { proj_log_level(ctx, PJ_LOG_NONE); }
    ~Holder() { proj_context_destroy(ctx); }
  };
  thread_local Holder holder;
  return holder.ctx;
}

struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

std::string lastProjError() {
  int e = proj_context_errno(context());
  const char* s = proj_context_errno_string(context(), e);
  return s != nullptr ? s : "unknown PROJ error";
}

bool isCrsType(PJ_TYPE t) {
  switch (t) {
    case PJ_TYPE_GEOGRAPHIC_2D_CRS:
    case PJ_TYPE_GEOGRAPHIC_3D_CRS:
    case PJ_TYPE_GEOCENTRIC_CRS:
    case PJ_TYPE_PROJECTED_CRS:
    case PJ_TYPE_COMPOUND_CRS:
    case PJ_TYPE_BOUND_CRS:
    case PJ_TYPE_VERTICAL_CRS:
    case PJ_TYPE_ENGINEERING_CRS:
    case PJ_TYPE_OTHER_CRS:
    case PJ_TYPE_CRS:
    case PJ_TYPE_GEODETIC_CRS:
    case PJ_TYPE_TEMPORAL_CRS:
      return true;
    default:
      return false;
  }
}

//! Strips bound and compound wrappers down to the horizontal CRS.
PjPtr horizontalOf(PJ* obj) {
  PjPtr cur(proj_clone(context(), obj));
  for (int guard = 0; guard < 4 && cur; ++guard) {
    PJ_TYPE t = proj_get_type(cur.get());
    if (t == PJ_TYPE_BOUND_CRS) {
      cur.reset(proj_get_source_crs(context(), cur.get()));
    } else if (t == PJ_TYPE_COMPOUND_CRS) {
      cur.reset(proj_crs_get_sub_crs(context(), cur.get(), 0));
    } else {
      break;
    }
  }
  return cur;
}

std::string verticalNameOf(PJ* obj) {
  PjPtr cur(proj_clone(context(), obj));
  if (proj_get_type(cur.get()) == PJ_TYPE_BOUND_CRS) cur.reset(proj_get_source_crs(context(), cur.get()));
  if (!cur || proj_get_type(cur.get()) != PJ_TYPE_COMPOUND_CRS) return {};
  PjPtr v(proj_crs_get_sub_crs(context(), cur.get(), 1));
  if (!v) return {};
  const char* n = proj_get_name(v.get());
  return n != nullptr ? n : "";
}

Crs fromPj(PJ* obj, const std::string& what) {
  const char* options[] = {"MULTILINE=NO", nullptr};
  const char* wkt = proj_as_wkt(context(), obj, PJ_WKT2_2019, options);
  if (wkt == nullptr) throw CrsError("the CRS of " + what + " cannot be written as WKT: " + lastProjError());
  return Crs::fromWkt(wkt, what);
}
}  // namespace

Crs Crs::fromUserText(const std::string& text, const std::string& what) {
  std::string def = text;
  std::error_code ec;
  if (def.size() < 4096 && std::filesystem::is_regular_file(def, ec)) {
    std::ifstream f(def);
    std::stringstream ss;
    ss << f.rdbuf();
    def = ss.str();
  }
  PjPtr obj(proj_create(context(), def.c_str()));
  if (!obj || !isCrsType(proj_get_type(obj.get()))) {
    throw CrsError(
        what + " '" + text +
        "' is not a known coordinate reference system; give e.g. 'EPSG:32619', a WKT string or a PROJ string");
  }
  return fromPj(obj.get(), what);
}

Crs Crs::fromWkt(const std::string& wktText, const std::string& what) {
  // WKT only: proj_create would also take a name and search PROJ's database for it, which
  // costs a second or more for text such as "EPSGstate9" (found by fuzz_rundir).
  PjPtr obj(proj_create_from_wkt(context(), wktText.c_str(), nullptr, nullptr, nullptr));
  if (!obj || !isCrsType(proj_get_type(obj.get()))) {
    throw CrsError("the CRS of " + what + " is not a valid WKT coordinate reference system");
  }
  Crs c;
  const char* options[] = {"MULTILINE=NO", nullptr};
  const char* w = proj_as_wkt(context(), obj.get(), PJ_WKT2_2019, options);
  c.wkt_ = w != nullptr ? w : wktText;
  const char* n = proj_get_name(obj.get());
  c.name_ = n != nullptr ? n : "";
  PjPtr h = horizontalOf(obj.get());
  if (h) {
    PJ_TYPE t = proj_get_type(h.get());
    c.geographic_ = t == PJ_TYPE_GEOGRAPHIC_2D_CRS || t == PJ_TYPE_GEOGRAPHIC_3D_CRS;
    c.projected_ = t == PJ_TYPE_PROJECTED_CRS;
  }
  const char* auth = proj_get_id_auth_name(obj.get(), 0);
  const char* code = proj_get_id_code(obj.get(), 0);
  if (auth != nullptr && code != nullptr) c.code_ = std::string(auth) + ":" + code;
  c.vertical_ = verticalNameOf(obj.get());
  return c;
}

Crs Crs::utmFor(double lonDeg, double latDeg) {
  int zone = static_cast<int>(std::floor((lonDeg + 180.0) / 6.0)) + 1;
  zone = std::clamp(zone, 1, 60);
  int code = (latDeg >= 0 ? 32600 : 32700) + zone;
  return fromUserText("EPSG:" + std::to_string(code), "the UTM zone");
}

Crs Crs::horizontal() const {
  if (empty()) return {};
  PjPtr obj(proj_create(context(), wkt_.c_str()));
  PjPtr h = horizontalOf(obj.get());
  if (!h) return *this;
  return fromPj(h.get(), "the horizontal CRS");
}

Crs Crs::withVerticalOf(const Crs& source) const {
  if (empty() || source.verticalName().empty()) return *this;
  PjPtr src(proj_create(context(), source.wkt().c_str()));
  if (src && proj_get_type(src.get()) == PJ_TYPE_BOUND_CRS) src.reset(proj_get_source_crs(context(), src.get()));
  if (!src || proj_get_type(src.get()) != PJ_TYPE_COMPOUND_CRS) return *this;
  PjPtr vertical(proj_crs_get_sub_crs(context(), src.get(), 1));
  PjPtr self(proj_create(context(), wkt_.c_str()));
  PjPtr horiz = self ? horizontalOf(self.get()) : PjPtr();
  if (!vertical || !horiz) return *this;
  const char* hn = proj_get_name(horiz.get());
  const char* vn = proj_get_name(vertical.get());
  const std::string name = std::string(hn != nullptr ? hn : "") + " + " + (vn != nullptr ? vn : "");
  PjPtr compound(proj_create_compound_crs(context(), name.c_str(), horiz.get(), vertical.get()));
  if (!compound) return *this;
  return fromPj(compound.get(), "the compound CRS " + name);
}

bool Crs::equivalentTo(const Crs& other) const {
  if (empty() || other.empty()) return empty() == other.empty();
  if (wkt_ == other.wkt_) return true;
  PjPtr a(proj_create(context(), wkt_.c_str()));
  PjPtr b(proj_create(context(), other.wkt_.c_str()));
  if (!a || !b) return false;
  return proj_is_equivalent_to_with_ctx(context(), a.get(), b.get(), PJ_COMP_EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS) != 0;
}

struct Transformer::Impl {
  PjPtr pj;
  std::string description;
};

Transformer::Transformer(const Crs& sourceCrs, const Crs& targetCrs) {
  // afm transforms map coordinates only: a vertical datum (BAG: MLLW depth) stays as it is.
  const Crs source = sourceCrs.verticalName().empty() ? sourceCrs : sourceCrs.horizontal();
  const Crs target = targetCrs.verticalName().empty() ? targetCrs : targetCrs.horizontal();
  if (source.equivalentTo(target)) return;
  PjPtr s(proj_create(context(), source.wkt().c_str()));
  PjPtr t(proj_create(context(), target.wkt().c_str()));
  if (!s || !t) throw CrsError("cannot read the CRSs to transform between");
  PjPtr op(proj_create_crs_to_crs_from_pj(context(), s.get(), t.get(), nullptr, nullptr));
  if (!op) {
    throw CrsError("no transformation from '" + source.name() + "' to '" + target.name() + "': " + lastProjError());
  }
  PjPtr norm(proj_normalize_for_visualization(context(), op.get()));
  if (!norm) throw CrsError("cannot normalise the axis order from '" + source.name() + "' to '" + target.name() + "'");
  impl_ = std::make_unique<Impl>();
  impl_->pj = std::move(norm);
  impl_->description = "'" + source.name() + "' to '" + target.name() + "'";
}

Transformer::~Transformer() = default;
Transformer::Transformer(Transformer&&) noexcept = default;
Transformer& Transformer::operator=(Transformer&&) noexcept = default;

void Transformer::transform(std::vector<double>& x, std::vector<double>& y, const std::string& what) const {
  if (!impl_ || x.empty()) return;
  const size_t n = x.size();
  proj_trans_generic(impl_->pj.get(), PJ_FWD, x.data(), sizeof(double), n, y.data(), sizeof(double), n, nullptr, 0, 0,
                     nullptr, 0, 0);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw CrsError("point " + std::to_string(i + 1) + " of " + what + " cannot be transformed from " +
                     impl_->description + "; check the source CRS (" + option("source_srs") +
                     ") and the coordinate order");
    }
  }
}

}  // namespace afm::geo
