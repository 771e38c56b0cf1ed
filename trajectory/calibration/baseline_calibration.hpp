#pragma once
// On-the-fly calibration of dead-reckoning sensors from GNSS over long baselines: for each baseline the sensor's integrated quantity is compared with what GNSS says, and
// the per-baseline values are averaged. The mean is the estimate; the standard deviation of the
// per-baseline values, and that of the mean (sd / sqrt(n)), are its measure of reliability.
//   - Odometer scale: GNSS path length / integrated odometer distance (the factor that corrects the
//     odometer), per baseline of at least `min_length_m`.
//   - Gyro z offset: (integrated yaw rate - GNSS azimuth change) / duration, per baseline of
//     `duration_s`; the yaw rate is positive clockwise seen from above (a down-axis gyro), like
//     the azimuth.

#include "trajectory/time/time_series.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::trajectory {

struct CalibrationEstimate {
  double value = 0.0;       ///< mean over the baselines
  double std_dev = 0.0;     ///< of the per-baseline values (n - 1); 0 with one baseline
  double sigma_mean = 0.0;  ///< std_dev / sqrt(n)
  std::vector<double> per_baseline;
  std::size_t baselines() const { return per_baseline.size(); }
};

/// GNSS positions in a local horizontal frame (east, north [m], e.g. trajectory::EnuFrame) at
/// `t_s`, and the odometer speed [m/s] (integrated by the trapezoid rule) on the same time scale.
/// The path length sums chords between fixes at least `step_m` apart, so position noise does not
/// lengthen it and curves are followed. Throws std::invalid_argument if no baseline fits.
CalibrationEstimate odometer_scale_from_gnss(const std::vector<double>& t_s, const std::vector<Eigen::Vector2d>& en_m,
                                             const TimeSeries<1>& odometer_speed_mps, double min_length_m = 100.0,
                                             double step_m = 10.0);

/// GNSS course over ground [rad, from north, clockwise] at `t_s` (only samples taken while moving),
/// and the yaw-rate gyro [rad/s]. Throws std::invalid_argument if no baseline fits.
CalibrationEstimate gyro_z_offset_from_gnss(const std::vector<double>& t_s, const std::vector<double>& course_rad,
                                            const TimeSeries<1>& yaw_rate_radps, double duration_s = 10.0);

}  // namespace georeg::trajectory
