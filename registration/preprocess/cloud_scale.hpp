#pragma once
// The scale of a cloud, for options the user leaves unset: its point spacing (median distance to
// the nearest neighbour) and the voxel that downsamples it to a workable size. A median spacing
// alone misleads on scanner patterns: an HDL-32E's points lie 1 cm apart along a ring but its
// rings 0.2-2 m apart, so the voxel is chosen by what it keeps instead — the largest edge on the
// 1-2-2.5-5 ladder that keeps at least `min_points` occupied voxels. That is the grain at which a
// cloud of any sampling pattern still has enough points for a well-conditioned registration.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace georeg::registration {

/// Median nearest-neighbour distance [m] of `points` (non-finite ones skipped), from at most
/// `sample` of them; 0 for fewer than two points. Duplicates count with their zero distance.
double median_point_spacing(const std::vector<Eigen::Vector3d>& points, std::size_t sample = 2000);

/// Number of occupied voxels of edge `voxel` [m] (non-finite points skipped).
std::size_t occupied_voxels(const std::vector<Eigen::Vector3d>& points, double voxel);

/// The largest voxel of 1, 2, 2.5 or 5 times a power of ten that keeps at least `min_points`
/// occupied voxels; 0 (no downsampling) for a cloud of fewer points than that.
double voxel_keeping(const std::vector<Eigen::Vector3d>& points, std::size_t min_points);

}  // namespace georeg::registration
