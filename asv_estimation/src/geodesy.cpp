#include "asv_estimation/geodesy.h"

#include <proj.h>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>

namespace asv_estimation {

struct GeodeticConverter::Impl {
  std::unique_ptr<GeographicLib::LocalCartesian> local;
  PJ_CONTEXT* context = nullptr;
  PJ* lv95 = nullptr;
  ~Impl() {
    if (lv95) proj_destroy(lv95);
    if (context) proj_context_destroy(context);
  }
};

GeodeticConverter::Frame GeodeticConverter::frameFromName(const std::string& name) {
  if (name == "local_enu") return Frame::kLocalEnu;
  if (name == "lv95") return Frame::kLv95;
  if (name == "utm") return Frame::kUtm;
  throw GeodesyError("unknown world frame type '" + name + "' (local_enu, lv95 or utm)");
}

GeodeticConverter::GeodeticConverter(Frame frame, const GeodeticDatum& datum)
    : frame_(frame), datum_(datum), impl_(new Impl) {
  if (!std::isfinite(datum.latitude_deg) || !std::isfinite(datum.longitude_deg) ||
      !std::isfinite(datum.height_m) || std::abs(datum.latitude_deg) > 90.0) {
    throw GeodesyError("geodetic datum is not a valid WGS84 position");
  }
  switch (frame) {
    case Frame::kLocalEnu:
      impl_->local.reset(new GeographicLib::LocalCartesian(datum.latitude_deg, datum.longitude_deg,
                                                           datum.height_m));
      break;
    case Frame::kUtm:
      utm_zone_ = GeographicLib::UTMUPS::StandardZone(datum.latitude_deg, datum.longitude_deg);
      utm_north_ = datum.latitude_deg >= 0.0;
      break;
    case Frame::kLv95: {
      // Own context: a converter may live in any nodelet thread.
      impl_->context = proj_context_create();
      // EPSG:4326 axis order is (latitude, longitude); EPSG:2056 is (E, N).
      impl_->lv95 = proj_create_crs_to_crs(impl_->context, "EPSG:4326", "EPSG:2056", nullptr);
      if (!impl_->lv95) {
        throw GeodesyError(std::string("PROJ cannot create EPSG:4326 -> EPSG:2056: ") +
                           proj_errno_string(proj_context_errno(impl_->context)));
      }
      break;
    }
  }
}

GeodeticConverter::~GeodeticConverter() = default;

bool GeodeticConverter::toWorld(double lat, double lon, double h, Eigen::Vector3d* enu) const {
  if (!std::isfinite(lat) || !std::isfinite(lon) || !std::isfinite(h) || std::abs(lat) > 90.0 ||
      lon < -180.0 || lon > 360.0) {
    return false;
  }
  switch (frame_) {
    case Frame::kLocalEnu: {
      double e, n, u;
      impl_->local->Forward(lat, lon, h, e, n, u);
      *enu = Eigen::Vector3d(e, n, u);
      return true;
    }
    case Frame::kUtm: {
      int zone;
      bool north;
      double e, n;
      try {
        GeographicLib::UTMUPS::Forward(lat, lon, zone, north, e, n, utm_zone_);
      } catch (const GeographicLib::GeographicErr&) {
        return false;  // too far outside the datum's zone
      }
      // A southern fix of a northern-zone frame keeps the northern false northing (negative N).
      if (north != utm_north_) n += north ? 10000000.0 : -10000000.0;
      *enu = Eigen::Vector3d(e, n, h - datum_.height_m);
      return true;
    }
    case Frame::kLv95: {
      proj_errno_reset(impl_->lv95);
      const PJ_COORD out = proj_trans(impl_->lv95, PJ_FWD, proj_coord(lat, lon, 0.0, 0.0));
      if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || proj_errno(impl_->lv95) != 0) {
        return false;
      }
      *enu = Eigen::Vector3d(out.xy.x, out.xy.y, h - datum_.height_m);
      return true;
    }
  }
  return false;
}

double GeodeticConverter::gridConvergence(double lat, double lon) const {
  constexpr double kMetersPerDegreeLat = 111132.0;  // only the direction matters
  const double dlat = 1.0 / kMetersPerDegreeLat;
  Eigen::Vector3d a, b;
  if (!toWorld(lat, lon, datum_.height_m, &a) || !toWorld(lat + dlat, lon, datum_.height_m, &b)) {
    return 0.0;
  }
  const Eigen::Vector3d d = b - a;
  return std::atan2(d.x(), d.y());  // true north seen in grid axes, positive towards east
}

double GeodeticConverter::distanceFromDatum(double latitude_deg, double longitude_deg) const {
  if (!std::isfinite(latitude_deg) || !std::isfinite(longitude_deg) ||
      std::abs(latitude_deg) > 90.0)
    return std::nan("");
  double distance_m = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(datum_.latitude_deg, datum_.longitude_deg, latitude_deg,
                                           longitude_deg, distance_m);
  return distance_m;
}

}  // namespace asv_estimation
