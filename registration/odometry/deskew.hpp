#pragma once
// De-skewing of one rotating-LiDAR sweep with a constant-velocity motion (KISS-ICP, Vizzo et al.
// 2023, RA-L, sec. III-A): a point measured at sweep fraction s in [0, 1] is moved into the sensor
// frame at the reference fraction s_ref by p* = Exp((s - s_ref) * Log(T_prev_curr)) * p, where
// T_prev_curr is the sensor's motion over one sweep (the previous registered motion, the
// constant-velocity model of sec. III-A). With s_ref = 0.5 the de-skewed cloud is the sensor at
// mid-sweep, the paper's choice; the pose estimated for it belongs to that instant.
//
// The fraction comes from the point's own time when the cloud carries it, else from its azimuth
// (KITTI .bin has no time: the sweep is assumed to start and end behind the sensor, at azimuth
// +-pi, and to turn clockwise seen from above as the HDL-64E does).

#include "io/point_cloud.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace georeg::registration {

enum class SweepTiming {
  Auto,     ///< per-point time if the cloud has it, else azimuth
  Time,     ///< per-point time only (a cloud without time is an error)
  Azimuth,  ///< azimuth only, even if times exist
};

struct DeskewOptions {
  SweepTiming timing = SweepTiming::Auto;
  bool clockwise = true;          ///< azimuth timing: sensor turns clockwise seen from above (+z)
  double reference_fraction = 0.5;  ///< s_ref in [0, 1]: sweep instant the output frame belongs to

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Sweep fraction s in [0, 1] of every point: (t - t_min) / (t_max - t_min) from per-point time,
/// or from azimuth as stated above. Throws std::invalid_argument if timing is Time and the cloud
/// has no time, or if the times span zero.
std::vector<double> sweep_fractions(const io::PointCloud& cloud, const DeskewOptions& options = {});

/// The cloud with every point moved as stated above; attributes are kept, times unchanged.
/// `T_prev_curr` is the motion over one full sweep (pose of the sweep's end in its start frame).
io::PointCloud deskew(const io::PointCloud& cloud, const Eigen::Isometry3d& T_prev_curr,
                      const DeskewOptions& options = {});

}  // namespace georeg::registration
