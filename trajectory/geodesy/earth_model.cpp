#include "trajectory/geodesy/earth_model.hpp"

#include <GeographicLib/NormalGravity.hpp>

namespace georeg::trajectory {

TangentFrame::TangentFrame(const Geodetic& origin) : enu_(origin) {
  omega_ie_t_ = enu_.R_enu_ecef() * Eigen::Vector3d(0.0, 0.0, kEarthRotationRate);
}

Eigen::Vector3d TangentFrame::gravity(const Eigen::Vector3d& p_t) const {
  const Eigen::Vector3d x = enu_.to_ecef(Enu{p_t}).xyz_m;
  double gx = 0.0, gy = 0.0, gz = 0.0;
  // U() returns normal gravity = gravitation of the level ellipsoid + centrifugal acceleration.
  GeographicLib::NormalGravity::WGS84().U(x.x(), x.y(), x.z(), gx, gy, gz);
  return enu_.R_enu_ecef() * Eigen::Vector3d(gx, gy, gz);
}

Eigen::Matrix3d TangentFrame::R_enu_t(const Eigen::Vector3d& p_t) const {
  const Geodetic here = to_geodetic(p_t);
  return R_enu_ecef(here) * enu_.R_enu_ecef().transpose();
}

}  // namespace georeg::trajectory
