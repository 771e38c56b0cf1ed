#include "registration/search/ndt_map.hpp"

#include <Eigen/Eigenvalues>

#include <stdexcept>

namespace georeg::registration {

NdtMap::NdtMap(const std::vector<Eigen::Vector3d>& points, double resolution, int min_points,
               const Eigen::Vector3d& origin)
    : resolution_(resolution), inv_resolution_(1.0 / resolution), hash_(points.size() / 8 + 16) {
  if (!(resolution > 0.0)) throw std::invalid_argument("NdtMap: resolution must be positive");
  if (min_points < 4) throw std::invalid_argument("NdtMap: min_points must be >= 4");

  // Sums are taken about the first point of each voxel so UTM-scale coordinates keep precision.
  std::vector<Eigen::Vector3d> anchor, sum;
  std::vector<Eigen::Matrix3d> sum_sq;
  std::vector<int> count;
  for (const Eigen::Vector3d& input : points) {
    if (!input.allFinite()) continue;
    const Eigen::Vector3d p = input - origin;
    bool inserted = false;
    const std::uint32_t v = hash_.insert(voxel_key(p, inv_resolution_), inserted);
    if (inserted) {
      anchor.push_back(p);
      sum.push_back(Eigen::Vector3d::Zero());
      sum_sq.push_back(Eigen::Matrix3d::Zero());
      count.push_back(0);
    }
    const Eigen::Vector3d d = p - anchor[v];
    sum[v] += d;
    sum_sq[v].noalias() += d * d.transpose();
    ++count[v];
  }

  cell_of_voxel_.assign(anchor.size(), VoxelHash::kNone);
  cells_.reserve(anchor.size());
  for (std::size_t v = 0; v < anchor.size(); ++v) {
    if (count[v] < min_points) continue;
    const double n = count[v];
    const Eigen::Vector3d mean_d = sum[v] / n;
    // Unbiased sample covariance (Magnusson 2009, eq. 6.3).
    const Eigen::Matrix3d cov = (sum_sq[v] - n * mean_d * mean_d.transpose()) / (n - 1.0);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d lambda = eig.eigenvalues();
    const double floor = 0.01 * lambda(2);
    if (!(lambda(2) > 0.0)) continue;  // all points identical
    for (int i = 0; i < 3; ++i) lambda(i) = std::max(lambda(i), floor);
    const Eigen::Matrix3d& U = eig.eigenvectors();
    NdtCell cell;
    cell.mean = anchor[v] + mean_d;
    cell.inv_cov = U * lambda.cwiseInverse().asDiagonal() * U.transpose();
    cell.normal = U.col(0);
    cell_of_voxel_[v] = static_cast<std::uint32_t>(cells_.size());
    cells_.push_back(cell);
  }
}

int NdtMap::neighbours(const Eigen::Vector3d& p, std::uint32_t out[7]) const {
  static constexpr int kOffsets[7][3] = {{0, 0, 0},  {1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                         {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const VoxelKey c = voxel_key(p, inv_resolution_);
  int found = 0;
  for (const auto& o : kOffsets) {
    const std::uint32_t v = hash_.find({c.x + o[0], c.y + o[1], c.z + o[2]});
    if (v == VoxelHash::kNone) continue;
    const std::uint32_t cell = cell_of_voxel_[v];
    if (cell != VoxelHash::kNone) out[found++] = cell;
  }
  return found;
}

}  // namespace georeg::registration
