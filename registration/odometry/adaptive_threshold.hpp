#pragma once
// The adaptive correspondence threshold of KISS-ICP (Vizzo et al. 2023, RA-L, sec. III-C).
// After each registration the deviation of the registered pose from the constant-velocity
// prediction, Delta = T_pred^-1 * T_reg, is turned into the largest displacement it causes on a
// point at the sensor's maximum range r_max:
//   delta_rot = 2 r_max sin(theta / 2)   (theta: rotation angle of Delta),
//   delta_trans = |t(Delta)|,  delta = delta_rot + delta_trans,
// and the threshold is tau = 3 sigma with sigma^2 the mean of delta^2 over the frames seen so far.
// Frames in which the sensor moved less than min_motion are left out: standing still says
// nothing about how wrong the motion model is. Until a frame counts, tau = initial_threshold.

#include <Eigen/Geometry>

#include <cstddef>
#include <string>

namespace georeg::registration {

struct AdaptiveThresholdOptions {
  double initial_threshold = 2.0;  ///< [m] tau before any frame counts (KISS-ICP default)
  double min_motion = 0.1;         ///< [m] frames moving less are not counted (KISS-ICP default)
  double max_range = 100.0;        ///< [m] r_max of the point-displacement bound

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

class AdaptiveThreshold {
 public:
  explicit AdaptiveThreshold(const AdaptiveThresholdOptions& options = {});

  /// Records one frame: `model_deviation` = T_pred^-1 * T_reg, `motion` = the frame's registered
  /// motion T_prev^-1 * T_reg (only its length is used, against min_motion).
  void update(const Eigen::Isometry3d& model_deviation, const Eigen::Isometry3d& motion);

  /// tau = 3 sigma [m], or initial_threshold while no frame counts.
  double threshold() const;
  /// sigma [m] (0 while no frame counts).
  double sigma() const;
  std::size_t samples() const { return samples_; }

  /// delta of one deviation as defined above [m].
  static double model_error(const Eigen::Isometry3d& model_deviation, double max_range);

 private:
  AdaptiveThresholdOptions options_;
  double sum_sq_ = 0.0;
  std::size_t samples_ = 0;
};

}  // namespace georeg::registration
