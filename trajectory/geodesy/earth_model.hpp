#pragma once
// The Earth model shared by the strapdown mechanisation (trajectory/ins_*) and the sensor
// simulator (pipeline/simulation/simulate): an Earth-fixed local tangent frame `t` (east-north-up axes at a
// stated geodetic origin, so it is ECEF rotated and shifted), the Earth's rotation rate expressed in
// it, and WGS 84 normal gravity (gravitation plus centrifugal acceleration, GeographicLib's
// NormalGravity) at any position in it.
//
// Mechanising in an Earth-fixed Cartesian frame keeps the equations exact at any distance from
// the origin (Groves 2013, "Principles of GNSS, Inertial, and Multisensor Integrated Navigation
// Systems", 2nd ed., sec. 5.3, ECEF-frame equations, rotated into t):
//   C_dot = C_tb [omega_ib^b x] - [omega_ie^t x] C_tb
//   v_dot = C_tb f^b - 2 omega_ie^t x v^t + g^t(r)
//   r_dot = v^t
// Local-level attitude (roll, pitch, heading) is taken in the ENU frame at the point itself
// (R_enu_t), not at the origin, so it stays true far from the origin.

#include "trajectory/geodesy/geodesy.hpp"

#include <Eigen/Core>

namespace georeg::trajectory {

/// WGS 84 Earth rotation rate [rad/s] (NIMA TR8350.2).
inline constexpr double kEarthRotationRate = 7.292115e-5;

class TangentFrame {
 public:
  explicit TangentFrame(const Geodetic& origin);

  const EnuFrame& enu() const { return enu_; }
  const Geodetic& origin() const { return enu_.origin(); }
  /// omega_ie^t: Earth rotation expressed in the tangent frame [rad/s] (constant).
  const Eigen::Vector3d& omega_ie() const { return omega_ie_t_; }
  /// Normal gravity g^t [m/s^2] at position p_t (gravitation + centrifugal), exact for WGS 84.
  Eigen::Vector3d gravity(const Eigen::Vector3d& p_t) const;
  /// Rotation from tangent-frame to local ENU components at p_t (identity at the origin).
  Eigen::Matrix3d R_enu_t(const Eigen::Vector3d& p_t) const;

  Geodetic to_geodetic(const Eigen::Vector3d& p_t) const { return enu_.to_geodetic(Enu{p_t}); }
  Eigen::Vector3d from_geodetic(const Geodetic& p) const { return enu_.from_geodetic(p).enu_m; }
  Eigen::Vector3d from_ecef(const Ecef& p) const { return enu_.from_ecef(p).enu_m; }

 private:
  EnuFrame enu_;
  Eigen::Vector3d omega_ie_t_;
};

}  // namespace georeg::trajectory
