#pragma once
// RANSAC over minimal 3-point samples of putative correspondences (Fischler & Bolles 1981), with
// the pre-rejection of Buch, Kraft, Kamarainen, Petersen & Krueger 2013 ("Pose estimation using
// local structural similarity measures and geometric consistency in voting", ICRA; PCL's
// SampleConsensusPrerejective): a sample whose three edge lengths differ between source and
// target (ratio below ransac_edge_similarity, or by more than 2 * noise_bound) cannot be all
// inliers of a rigid motion and is dropped before any fit or scoring.
//
// A hypothesis scores by its inlier count (residual <= noise_bound), ties broken by the smaller
// sum of inlier residuals. Samples are drawn in fixed batches, serially, from one
// std::mt19937_64(seed); each batch is scored in parallel and its best found in sample order, so
// the result is identical for every thread count. After each batch the number of hypotheses needed
// for `ransac_confidence` with the best inlier ratio so far, log(1 - p) / log(1 - w^3), ends the
// loop when reached.

#include "registration/coarse/robust_global.hpp"

namespace georeg::registration {

/// RANSAC estimate (before finalize_coarse_result). Fills T_target_source, iterations, inliers.
CoarseResult solve_ransac(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                          const RobustSolverOptions& options);

}  // namespace georeg::registration
