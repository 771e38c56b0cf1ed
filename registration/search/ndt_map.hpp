#pragma once
// The NDT target model (Biber & Strasser 2003; Magnusson 2009, ch. 6): a voxel grid whose
// occupied cells hold the mean and inverse covariance of their points. Covariances are
// regularised as Magnusson 2009 sec. 6.2 suggests: eigenvalues below 1% of the largest are raised
// to it, so flat cells stay invertible. Lookup of the cells around a query never allocates.

#include "registration/search/voxel_hash.hpp"

#include <Eigen/Core>

#include <vector>

namespace georeg::registration {

struct NdtCell {
  Eigen::Vector3d mean;
  Eigen::Matrix3d inv_cov;   ///< [1/m^2]
  Eigen::Vector3d normal;    ///< eigenvector of the smallest eigenvalue (for degeneracy checks)
};

class NdtMap {
 public:
  /// `resolution` is the cell edge [m]; cells with fewer than `min_points` points are dropped.
  /// The map is built in the frame of `origin`: cell means are points - origin (the input is not
  /// copied); non-finite points are skipped.
  NdtMap(const std::vector<Eigen::Vector3d>& points, double resolution, int min_points = 6,
         const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

  double resolution() const { return resolution_; }
  std::size_t num_cells() const { return cells_.size(); }
  const NdtCell& cell(std::uint32_t i) const { return cells_[i]; }

  /// Cells of the voxel holding `p` and of its six face neighbours (Magnusson's DIRECT7).
  /// Writes up to 7 indices to `out`; returns how many.
  int neighbours(const Eigen::Vector3d& p, std::uint32_t out[7]) const;

 private:
  double resolution_;
  double inv_resolution_;
  VoxelHash hash_;                     // voxel -> index into cell_of_voxel_
  std::vector<std::uint32_t> cell_of_voxel_;  // kNone where the voxel has too few points
  std::vector<NdtCell> cells_;
};

}  // namespace georeg::registration
