#pragma once
// Fast Point Feature Histograms (Rusu, Blodow & Beetz 2009, "Fast Point Feature Histograms (FPFH)
// for 3D registration", ICRA) and the normals they need.
//
// For a pair (p_s, n_s), (p_t, n_t) the Darboux frame u = n_s, v = d x u, w = u x v (d the unit
// vector from p_s to p_t, the source chosen as the point whose normal makes the smaller angle with
// the connecting line, sec. III) gives three angles: alpha = v . n_t, phi = u . d,
// theta = atan2(w . n_t, u . n_t); v takes PCL's sign (the paper's u x d mirrors alpha and theta,
// which only mirrors the bins). The simplified histogram SPFH(p) bins them over p's neighbours
// within `feature_radius` (11 bins each, 33 in all); FPFH(p) = SPFH(p) + 1/k sum_k SPFH(p_k) / w_k
// with w_k the distance to neighbour k (eq. 3). Each 11-bin block is normalised to sum 100, as in
// PCL and Open3D, so descriptors of sparse and dense regions compare.
//
// Normals are oriented towards a viewpoint (the scanner position in the cloud's frame): the
// angles above change sign with a flipped normal, so a consistent orientation is what makes the
// descriptor repeatable between two scans.
//
// The pair features are computed in float in one vectorised loop per point (multiversion.hpp),
// with a polynomial atan2 (1.2e-7 rad); against a double-precision evaluation with std::atan2
// descriptors agree to ~1e-7 relative except where a pair sits on a bin edge (test_coarse_
// registration, Fpfh.AgreesWithTheDefinitionInDoublePrecision). A near-tie in the choice of the
// source point (equal normals) keeps the given order, so rounding cannot flip phi's sign.
//
// Every point's output depends only on its neighbourhood, so results are bit-identical for any
// thread count. Neighbour lists are found once and kept in flat arrays (no allocation per point;
// n * max_neighbors * 8 bytes: 2 MB for 2.6k keypoints at the default 100, 80 MB for 100k).

#include "registration/search/kdtree.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace georeg::registration {

inline constexpr int kFpfhBins = 11;           ///< per angle (Rusu 2009: 11 bins for each feature)
inline constexpr int kFpfhDim = 3 * kFpfhBins; ///< 33
using FpfhDescriptor = std::array<float, kFpfhDim>;

/// How a normal's sign is chosen: towards the scanner (its position in the cloud's frame must be
/// known), or from the cloud's own shape, which moves with the cloud: the normal points away from
/// the centroid of its k nearest points, k growing (3, 10, 30 times max_neighbors) until that
/// centroid lies clearly off the tangent plane (5 % of its distance), else away from the whole
/// cloud's centroid. Either rule must be used for both clouds of a pair.
enum class NormalOrientation { TowardViewpoint, AwayFromLocalCentroid };

struct NormalOptions {
  double radius = 1.0;        ///< neighbourhood radius [m] (> 0)
  int max_neighbors = 30;     ///< at most this many nearest within the radius (>= 3)
  NormalOrientation orientation = NormalOrientation::TowardViewpoint;
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< normals face this point [m, cloud frame]
  int threads = 1;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Which FPFH: the paper's, or one of the two libraries' readings of it (all share the pair
/// features and bins; both libraries weight by squared distance, see their fpfh sources):
///   Paper:  SPFH over the defined pairs, each block to 100; neighbours weighted 1/distance;
///           FPFH = SPFH + the weighted neighbours' SPFH renormalised to 100 per block (eq. 3);
///   Open3D: SPFH counts every neighbour (100 / (n - 1) each; an undefined pair adds its zero
///           features, i.e. bin 5 of each angle); weights 1/distance^2; own SPFH added;
///   Pcl:    SPFH 100 / (n - 1) per defined pair (undefined pairs add nothing); weights
///           1/distance^2; the point's own SPFH is not added.
enum class FpfhConvention { Paper, Open3D, Pcl };

struct FpfhOptions {
  double radius = 2.5;        ///< feature radius [m] (> 0); about 5 voxel edges is the usual choice
  int max_neighbors = 100;    ///< at most this many nearest within the radius (>= 2)
  FpfhConvention convention = FpfhConvention::Paper;
  int threads = 1;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Unit normals of `points` (indexed as the tree's points) from the covariance of their radius
/// neighbourhood; a point with fewer than 3 neighbours gets the zero vector (no normal).
std::vector<Eigen::Vector3d> estimate_normals(const KdTree& tree, const NormalOptions& options);

/// FPFH of every point of `tree` with `normals` (one per point). Points without a usable
/// neighbourhood (zero normal, or no neighbour with a normal) get an all-zero descriptor, which
/// the matcher skips (see feature_matching.hpp).
std::vector<FpfhDescriptor> compute_fpfh(const KdTree& tree, const std::vector<Eigen::Vector3d>& normals,
                                         const FpfhOptions& options);

/// True if the descriptor is all zeros (a point without a usable neighbourhood).
bool is_empty_descriptor(const FpfhDescriptor& d);

}  // namespace georeg::registration
