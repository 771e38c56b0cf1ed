// PCL 1.13 coarse peer: SampleConsensusPrerejective (Buch et al. 2013) on georeg's keypoints and
// FPFH descriptors, with the settings of PCL's tutorial "Robust pose estimation of rigid objects"
// (50000 iterations, 3 samples, correspondence randomness 5, edge similarity 0.9, inlier threshold
// 2.5 voxels, inlier fraction 0.25). Every PCL header of georeg_bench_coarse lives in this file.

#include "bench/peer_coarse.hpp"

#include <pcl/features/fpfh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>

#include <chrono>
#include <cstdlib>
#include <limits>

namespace georeg::bench {
namespace {

using Xyz = pcl::PointCloud<pcl::PointXYZ>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

// Untimed conversions to PCL's float types.
Xyz::Ptr to_pcl(const std::vector<Eigen::Vector3d>& points) {
  Xyz::Ptr c(new Xyz);
  c->reserve(points.size());
  for (const Eigen::Vector3d& q : points) c->push_back(pcl::PointXYZ(float(q.x()), float(q.y()), float(q.z())));
  return c;
}

Features::Ptr to_pcl_features(const std::vector<registration::FpfhDescriptor>& d) {
  Features::Ptr f(new Features);
  f->resize(d.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    for (int b = 0; b < registration::kFpfhDim; ++b) (*f)[i].histogram[b] = d[i][b];
  return f;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

CoarseEstimate pcl_prerejective(const CoarseFeatures& source, const CoarseFeatures& target,
                                const CoarseBenchParams& p, unsigned seed) {
  const Xyz::Ptr s = to_pcl(source.points), t = to_pcl(target.points);
  const Features::Ptr fs = to_pcl_features(source.descriptors), ft = to_pcl_features(target.descriptors);
  std::srand(seed);
  const auto t0 = std::chrono::steady_clock::now();
  pcl::SampleConsensusPrerejective<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> align;
  align.setInputSource(s);
  align.setSourceFeatures(fs);
  align.setInputTarget(t);
  align.setTargetFeatures(ft);
  align.setMaximumIterations(p.pcl_max_iterations);
  align.setNumberOfSamples(3);
  align.setCorrespondenceRandomness(5);
  align.setSimilarityThreshold(static_cast<float>(p.edge_similarity));
  align.setMaxCorrespondenceDistance(2.5 * p.voxel);
  align.setInlierFraction(0.25f);
  Xyz aligned;
  align.align(aligned);
  CoarseEstimate out;
  out.ms = ms_since(t0);
  out.T_target_source.matrix() = align.getFinalTransformation().cast<double>();
  out.converged = align.hasConverged();
  return out;
}

PeerFpfh pcl_fpfh(const CoarseFeatures& cloud, const CoarseBenchParams& p) {
  const Xyz::Ptr c = to_pcl(cloud.points);
  pcl::PointCloud<pcl::Normal>::Ptr n(new pcl::PointCloud<pcl::Normal>);
  n->resize(cloud.normals.size());
  for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
    const Eigen::Vector3d& v = cloud.normals[i];
    // georeg marks a point without a normal by the zero vector, PCL by NaN.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    (*n)[i] = v.isZero() ? pcl::Normal(nan, nan, nan) : pcl::Normal(float(v.x()), float(v.y()), float(v.z()));
  }
  Features out_features;
  PeerFpfh out;
  const auto t0 = std::chrono::steady_clock::now();
  pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(c);
  fpfh.setInputNormals(n);
  fpfh.setRadiusSearch(p.feature_radius);
  fpfh.compute(out_features);
  out.ms = ms_since(t0);
  out.descriptors.resize(out_features.size());
  for (std::size_t i = 0; i < out_features.size(); ++i)
    for (int b = 0; b < registration::kFpfhDim; ++b) out.descriptors[i][b] = out_features[i].histogram[b];
  return out;
}

}  // namespace georeg::bench
