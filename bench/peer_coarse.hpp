#pragma once
// What georeg_bench_coarse's translation units share: the features every coarse solver starts
// from, the settings derived from one keypoint voxel, and the per-peer entry points. PCL and
// Open3D headers stay in peer_pcl_coarse.cpp and peer_open3d_coarse.cpp (see peer.hpp for why).

#include "registration/coarse/fpfh.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace georeg::bench {

/// One cloud as every coarse solver receives it: georeg's voxel keypoints, their normals (facing
/// the scanner) and their FPFH descriptors, all in the cloud's input frame.
struct CoarseFeatures {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<registration::FpfhDescriptor> descriptors;
};

/// Settings for one pair, all scaled from the keypoint voxel as CoarseOptions::for_voxel does.
struct CoarseBenchParams {
  double voxel = 0.5;                ///< keypoint grid edge [m]
  double feature_radius = 2.5;       ///< FPFH radius [m] (5 voxels)
  int feature_max_neighbors = 100;   ///< FPFH neighbour cap (georeg, Open3D; PCL has none)
  double edge_similarity = 0.9;      ///< edge-length pre-rejection, every RANSAC
  int ransac_max_iterations = 100000;
  double ransac_confidence = 0.999;
  int pcl_max_iterations = 50000;    ///< PCL tutorial "Robust pose estimation of rigid objects"
};

/// What one peer call hands back: its estimate and the wall time of the call [ms].
struct CoarseEstimate {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  double ms = 0.0;
  bool converged = true;  ///< the peer's own flag where it has one (PCL hasConverged)
};

/// A peer's FPFH over the given keypoints and normals: wall time [ms] and descriptors.
struct PeerFpfh {
  double ms = 0.0;
  std::vector<registration::FpfhDescriptor> descriptors;
};

// --- PCL 1.13 (peer_pcl_coarse.cpp) -----------------------------------------------------------
/// pcl::SampleConsensusPrerejective<PointXYZ, PointXYZ, FPFHSignature33> on the given features,
/// seeded through std::srand (PCL draws with std::rand). Timed from setInput* (its target and
/// feature KD-trees are built there) to the end of align().
CoarseEstimate pcl_prerejective(const CoarseFeatures& source, const CoarseFeatures& target,
                                const CoarseBenchParams& p, unsigned seed);
/// pcl::FPFHEstimation (radius search, no neighbour cap) over the keypoints and normals.
PeerFpfh pcl_fpfh(const CoarseFeatures& cloud, const CoarseBenchParams& p);

// --- Open3D 0.16 (peer_open3d_coarse.cpp), one OpenMP thread -----------------------------------
/// RegistrationRANSACBasedOnFeatureMatching, seeded through utility::random::Seed.
CoarseEstimate open3d_ransac(const CoarseFeatures& source, const CoarseFeatures& target,
                             const CoarseBenchParams& p, unsigned seed);
/// FastGlobalRegistrationBasedOnFeatureMatching (deterministic; Zhou, Park & Koltun 2016).
CoarseEstimate open3d_fgr(const CoarseFeatures& source, const CoarseFeatures& target, const CoarseBenchParams& p);
/// ComputeFPFHFeature with KDTreeSearchParamHybrid(radius, max_nn) over the keypoints and normals.
PeerFpfh open3d_fpfh(const CoarseFeatures& cloud, const CoarseBenchParams& p);

}  // namespace georeg::bench
