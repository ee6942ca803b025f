// WGS84 -> metric world frame with ENU axes, the one place GPS fixes are converted.
//
// Three world frames (configuration `world_frame.type`):
//  - "local_enu": local tangent East-North-Up plane at a datum (GeographicLib::LocalCartesian);
//  - "lv95": Swiss LV95 / EPSG:2056 as in the paper (PROJ), east = E, north = N, up = ellipsoidal
//    height minus the datum height;
//  - "utm": UTM in the zone of the datum (GeographicLib::UTMUPS), up as for lv95.
// Projected frames are conformal, not aligned with true north away from their central meridian
// (grid convergence, ~0.6 deg at the paper's site for LV95): the compass is referenced to true
// north, so gridConvergence() gives the angle to add to a true heading to get a grid heading.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <stdexcept>
#include <string>

namespace asv_estimation {

class GeodesyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GeodeticDatum {
  double latitude_deg = 47.32023;   // [deg] WGS84
  double longitude_deg = 8.553017;  // [deg] WGS84
  double height_m = 406.0;          // [m] ellipsoidal
};

class GeodeticConverter {
 public:
  enum class Frame { kLocalEnu, kLv95, kUtm };
  /// Throws GeodesyError when the datum is not finite or PROJ cannot build the transformation.
  GeodeticConverter(Frame frame, const GeodeticDatum& datum);
  ~GeodeticConverter();
  GeodeticConverter(const GeodeticConverter&) = delete;
  GeodeticConverter& operator=(const GeodeticConverter&) = delete;

  static Frame frameFromName(const std::string& name);  // throws GeodesyError
  Frame frame() const { return frame_; }
  int utmZone() const { return utm_zone_; }

  /// ENU coordinates [m] of a WGS84 fix. Returns false for non-finite input, latitudes outside
  /// [-90, 90], longitudes outside [-180, 360] or a projection failure.
  bool toWorld(double latitude_deg, double longitude_deg, double height_m,
               Eigen::Vector3d* enu) const;
  /// Angle [rad] from true north to the world frame's grid north at the fix (positive east),
  /// from a 1 m northward finite difference.
  double gridConvergence(double latitude_deg, double longitude_deg) const;
  /// Geodesic distance [m] on the WGS84 ellipsoid from the datum to a fix (NaN when not finite).
  double distanceFromDatum(double latitude_deg, double longitude_deg) const;

 private:
  struct Impl;
  Frame frame_;
  GeodeticDatum datum_;
  int utm_zone_ = 0;
  bool utm_north_ = true;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asv_estimation
