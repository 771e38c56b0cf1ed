#pragma once
// Pairwise fine registration: point-to-point ICP (Besl & McKay 1992), point-to-plane ICP (Chen &
// Medioni 1992), GICP (Segal et al. 2009) and NDT point-to-distribution (Magnusson 2009), all
// solved by Gauss-Newton or Levenberg-Marquardt on SE(3) with right perturbations
// T <- T * exp(delta), delta = [rotation, translation].
//
// Pipeline (each timed in the result): shift both clouds to a local origin (UTM-scale input keeps
// full precision) -> voxel downsampling -> neighbour structures and covariances -> iterations with
// a shrinking correspondence gate (coarse-to-fine) -> quality evaluation and degeneracy check.
//
// Reductions over points are split into fixed blocks summed in block order, so results are
// bit-identical for every thread count.

#include "io/point_cloud.hpp"
#include "registration/factors/robust_kernel.hpp"
#include "registration/fine/registration_result.hpp"
#include "registration/fine/validity.hpp"

#include <functional>
#include <string>
#include <string_view>

namespace georeg::registration {

enum class Method { PointToPoint, PointToPlane, GICP, NDT };
enum class Optimizer { GaussNewton, LevenbergMarquardt };
/// Correspondence search structure: an exact KD-tree, or a voxel hash map (KISS-ICP) whose cell is
/// the level's final gate, exact within it; while the coarse-to-fine gate is wider than the cell,
/// matches are looked for in the 27 voxels around a point only.
enum class NeighborSearch { KdTree, VoxelMap };

const char* to_string(Method m);               ///< "icp", "plane", "gicp", "ndt"
Method parse_method(std::string_view name);     ///< throws std::invalid_argument naming the choices
const char* to_string(Optimizer o);            ///< "gn", "lm"
Optimizer parse_optimizer(std::string_view name);
const char* to_string(NeighborSearch s);       ///< "kdtree", "voxelmap"
NeighborSearch parse_neighbor_search(std::string_view name);

struct RegistrationOptions {
  Method method = Method::GICP;
  Optimizer optimizer = Optimizer::LevenbergMarquardt;
  NeighborSearch neighbor_search = NeighborSearch::KdTree;  ///< ICP, plane and GICP correspondences

  double voxel_size = 0.25;                   ///< [m]; 0 keeps every point
  double max_correspondence_distance = 1.0;   ///< final gate [m] (ICP, plane, GICP; and evaluation)
  /// Coarse-to-fine: the gate starts at this multiple of max_correspondence_distance and shrinks
  /// by gate_decay per iteration down to it. 1 disables the schedule.
  double initial_gate_factor = 4.0;
  double gate_decay = 0.7;

  /// Multi-resolution: level l (coarsest first) registers with 2^l times voxel_size,
  /// max_correspondence_distance and ndt_resolution, each level starting from the previous one's
  /// pose; this widens the basin of convergence. A coarse level's pose is kept only if the finest
  /// level (its points, the final gate) scores it no worse than the pose it started from (fitness
  /// at most 2 % lower; point-to-plane RMS not widened past the verdict's bound), so a coarse level cannot slide a
  /// good start away. 1 = single level; voxel_size = 0 (no
  /// downsampling) also means a single level.
  int pyramid_levels = 3;

  int num_neighbors = 20;          ///< k for covariances and normals
  double ndt_resolution = 1.0;     ///< NDT cell edge [m]
  double ndt_outlier_ratio = 0.55; ///< Magnusson 2009 eq. 6.8 mixture weight of the uniform part

  KernelSpec kernel;               ///< robust kernel on the per-point residual norm

  int max_iterations = 64;
  double rotation_eps = 1e-5;      ///< [rad] increment below which iterations stop
  double translation_eps = 1e-5;   ///< [m]
  double degeneracy_threshold = 1e-3;  ///< degeneracy_ratio below this flags the result

  int threads = 1;

  ValidityOptions validity;        ///< bounds of the result's verdict

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Per-iteration progress: iteration index, current gate [m], cost, inliers.
using IterationCallback = std::function<void(int, double, double, std::size_t)>;

/// Registers `source` onto `target`: returns T_target_source with p_target = T * p_source.
/// Throws std::invalid_argument for invalid options only; bad geometry is a result.
RegistrationResult register_clouds(const io::PointCloud& source, const io::PointCloud& target,
                                   const Eigen::Isometry3d& init_T_target_source,
                                   const RegistrationOptions& options,
                                   const IterationCallback& on_iteration = {});

}  // namespace georeg::registration
