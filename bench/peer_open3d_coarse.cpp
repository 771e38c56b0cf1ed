// Open3D 0.16 coarse peers: feature-based RANSAC and Fast Global Registration on georeg's keypoints
// and FPFH descriptors, with the settings of Open3D's global-registration tutorial
// (docs/tutorial/pipelines/global_registration: RANSAC threshold 1.5 voxels, mutual filter,
// edge-length 0.9 and distance checkers, RANSACConvergenceCriteria(100000, 0.999); FGR threshold
// 0.5 voxels). Every Open3D header of georeg_bench_coarse lives in this one file.

#include "bench/peer_coarse.hpp"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/FastGlobalRegistration.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Random.h>

#include <omp.h>

#include <chrono>
#include <functional>

namespace georeg::bench {
namespace {

namespace o3g = open3d::geometry;
namespace o3r = open3d::pipelines::registration;

// Untimed conversions: Open3D holds points as std::vector<Eigen::Vector3d>, features as a
// 33 x n double matrix.
o3g::PointCloud to_open3d(const CoarseFeatures& c) {
  o3g::PointCloud pc;
  pc.points_ = c.points;
  pc.normals_ = c.normals;
  return pc;
}

o3r::Feature to_open3d_feature(const CoarseFeatures& c) {
  o3r::Feature f;
  f.Resize(registration::kFpfhDim, static_cast<int>(c.descriptors.size()));
  for (std::size_t i = 0; i < c.descriptors.size(); ++i)
    for (int b = 0; b < registration::kFpfhDim; ++b) f.data_(b, static_cast<long>(i)) = c.descriptors[i][b];
  return f;
}

/// Runs `f` on one OpenMP thread (Open3D's RANSAC and FPFH loops are OpenMP), returning its time.
template <class F>
double single_thread_ms(F&& f) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  omp_set_num_threads(saved);
  return ms;
}

}  // namespace

CoarseEstimate open3d_ransac(const CoarseFeatures& source, const CoarseFeatures& target,
                             const CoarseBenchParams& p, unsigned seed) {
  const o3g::PointCloud s = to_open3d(source), t = to_open3d(target);
  const o3r::Feature fs = to_open3d_feature(source), ft = to_open3d_feature(target);
  const double threshold = 1.5 * p.voxel;
  const o3r::CorrespondenceCheckerBasedOnEdgeLength edge(p.edge_similarity);
  const o3r::CorrespondenceCheckerBasedOnDistance distance(threshold);
  open3d::utility::random::Seed(static_cast<int>(seed));
  o3r::RegistrationResult r;
  CoarseEstimate out;
  out.ms = single_thread_ms([&]() {
    r = o3r::RegistrationRANSACBasedOnFeatureMatching(
        s, t, fs, ft, /*mutual_filter=*/true, threshold, o3r::TransformationEstimationPointToPoint(false), 3,
        {std::cref<o3r::CorrespondenceChecker>(edge), std::cref<o3r::CorrespondenceChecker>(distance)},
        o3r::RANSACConvergenceCriteria(p.ransac_max_iterations, p.ransac_confidence));
  });
  out.T_target_source.matrix() = r.transformation_;
  out.converged = !r.correspondence_set_.empty();
  return out;
}

CoarseEstimate open3d_fgr(const CoarseFeatures& source, const CoarseFeatures& target, const CoarseBenchParams& p) {
  const o3g::PointCloud s = to_open3d(source), t = to_open3d(target);
  const o3r::Feature fs = to_open3d_feature(source), ft = to_open3d_feature(target);
  const o3r::FastGlobalRegistrationOption option(1.4, /*use_absolute_scale=*/true, true, 0.5 * p.voxel);
  o3r::RegistrationResult r;
  CoarseEstimate out;
  out.ms = single_thread_ms([&]() { r = o3r::FastGlobalRegistrationBasedOnFeatureMatching(s, t, fs, ft, option); });
  out.T_target_source.matrix() = r.transformation_;
  return out;
}

PeerFpfh open3d_fpfh(const CoarseFeatures& cloud, const CoarseBenchParams& p) {
  const o3g::PointCloud pc = to_open3d(cloud);
  std::shared_ptr<o3r::Feature> f;
  PeerFpfh out;
  out.ms = single_thread_ms([&]() {
    f = o3r::ComputeFPFHFeature(pc, o3g::KDTreeSearchParamHybrid(p.feature_radius, p.feature_max_neighbors));
  });
  out.descriptors.resize(f->Num());
  for (std::size_t i = 0; i < f->Num(); ++i)
    for (int b = 0; b < registration::kFpfhDim; ++b)
      out.descriptors[i][b] = static_cast<float>(f->data_(b, static_cast<long>(i)));
  return out;
}

}  // namespace georeg::bench
