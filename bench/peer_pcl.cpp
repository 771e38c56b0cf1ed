// PCL 1.13 peer: the same pipeline as georeg (voxel grid -> normals / covariances -> alignment from
// identity) built from PCL's own classes with their float defaults (PointXYZ, Scalar = float), as
// a PCL user would write it. Every PCL header of the benchmark lives in this one file.

#include "bench/peer.hpp"

#include <pcl/common/io.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace georeg::bench {
namespace {

using Xyz = pcl::PointCloud<pcl::PointXYZ>;
using XyzNormal = pcl::PointCloud<pcl::PointNormal>;

Xyz::Ptr to_pcl(const std::vector<Eigen::Vector3d>& points) {
  Xyz::Ptr cloud(new Xyz);
  cloud->reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  }
  return cloud;
}

Xyz::Ptr downsample(const Xyz::ConstPtr& cloud, double voxel) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;  // centroid per voxel, as georeg's voxel_downsample
  const float leaf = static_cast<float>(voxel);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(cloud);
  Xyz::Ptr out(new Xyz);
  grid.filter(*out);
  return out;
}

/// PCL keeps the iteration count protected (only NDT has a getter): expose it the same way for
/// every class.
template <class Registration>
class Counted : public Registration {
 public:
  int iterations() const { return this->nr_iterations_; }
};

/// Gate and iteration cap of the ICP family (NDT has no gate: its cells bound the search).
template <class Registration>
void set_common(Registration& reg, const BenchParams& p) {
  reg.setMaxCorrespondenceDistance(p.max_correspondence_distance);
  reg.setMaximumIterations(p.max_iterations);
}

template <class Registration, class Cloud>
RunOutcome align(Registration& reg, const Cloud& source, const Cloud& target) {
  reg.setInputSource(source);
  reg.setInputTarget(target);
  std::remove_const_t<typename Cloud::element_type> aligned;
  reg.align(aligned);  // guess = identity
  RunOutcome out;
  out.T_target_source = reg.getFinalTransformation().template cast<double>();
  out.iterations = reg.iterations();
  out.source_points = source->size();
  out.target_points = target->size();
  return out;
}

// ICP and ICP with normals (DefaultConvergenceCriteria) and NDT (its own loop) stop when the
// per-iteration increment has translation^2 <= TransformationEpsilon [m^2] and cos(angle) >=
// TransformationRotationEpsilon; ICP also when the MSE changes by < 1e-12 m^2 (fixed). With
// PCL's float matrices cos(angle) rounds to 1 below ~3e-4 rad, so translation decides.
template <class Registration>
void set_increment_convergence(Registration& reg, const BenchParams& p) {
  reg.setTransformationEpsilon(p.translation_eps * p.translation_eps);
  reg.setTransformationRotationEpsilon(std::cos(p.rotation_eps));
}

RunOutcome run_icp(const Xyz::ConstPtr& src, const Xyz::ConstPtr& tgt, const BenchParams& p) {
  const Xyz::ConstPtr s = downsample(src, p.voxel_size), t = downsample(tgt, p.voxel_size);
  Counted<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>> icp;
  set_common(icp, p);
  set_increment_convergence(icp, p);
  return align(icp, s, t);
}

RunOutcome run_plane(const Xyz::ConstPtr& src, const Xyz::ConstPtr& tgt, const BenchParams& p) {
  const Xyz::ConstPtr s = downsample(src, p.voxel_size), t = downsample(tgt, p.voxel_size);
  // Point-to-plane needs target normals only (as georeg's and Open3D's); source normals stay 0.
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(t);
  ne.setKSearch(p.num_neighbors);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  XyzNormal::Ptr sn(new XyzNormal), tn(new XyzNormal);
  pcl::copyPointCloud(*s, *sn);
  pcl::concatenateFields(*t, normals, *tn);

  Counted<pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal>> icp;
  set_common(icp, p);
  set_increment_convergence(icp, p);
  return align(icp, XyzNormal::ConstPtr(sn), XyzNormal::ConstPtr(tn));
}

RunOutcome run_gicp(const Xyz::ConstPtr& src, const Xyz::ConstPtr& tgt, const BenchParams& p) {
  const Xyz::ConstPtr s = downsample(src, p.voxel_size), t = downsample(tgt, p.voxel_size);
  Counted<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>> gicp;
  set_common(gicp, p);
  gicp.setCorrespondenceRandomness(p.num_neighbors);  // k of the covariances, computed in align()
  // GICP has its own test: stop when every element of the rotation block changes by less than
  // RotationEpsilon and every translation element by less than TransformationEpsilon [m]
  // (absolute, not squared, unlike ICP).
  gicp.setTransformationEpsilon(p.translation_eps);
  gicp.setRotationEpsilon(p.rotation_eps);
  return align(gicp, s, t);
}

/// PCL's tutorial values (registration/normal_distributions_transform) are More-Thuente step bound
/// 0.1 m and TransformationEpsilon 0.01, the bound on the squared translation of the increment
/// [m^2] with no rotation test: since no step exceeds 0.1 m, that test passes after the first
/// iteration. So NDT runs twice: as the tutorial says (`tutorial`), and with the other methods'
/// thresholds (translation^2 <= 1e-10 m^2, cos(angle) >= cos(1e-5 rad)).
RunOutcome run_ndt(const Xyz::ConstPtr& src, const Xyz::ConstPtr& tgt, const BenchParams& p,
                   bool tutorial) {
  const Xyz::ConstPtr s = downsample(src, p.voxel_size), t = downsample(tgt, p.voxel_size);
  Counted<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>> ndt;
  ndt.setMaximumIterations(p.max_iterations);
  ndt.setResolution(static_cast<float>(p.ndt_resolution));
  ndt.setStepSize(0.1);
  if (tutorial) {
    ndt.setTransformationEpsilon(0.01);
  } else {
    set_increment_convergence(ndt, p);
  }
  return align(ndt, s, t);  // setInputTarget inside builds the NDT cells: timed, as it should be
}

const char* variant_of(const std::string& method) {
  if (method == "icp") return "IterativeClosestPoint";
  if (method == "plane") return "IterativeClosestPointWithNormals";
  if (method == "gicp") return "GeneralizedIterativeClosestPoint";
  throw std::invalid_argument("pcl: unknown method '" + method + "'");
}

}  // namespace

std::vector<TimedRun> run_pcl(const io::PointCloud& source, const io::PointCloud& target,
                              const std::vector<std::string>& methods, const BenchParams& params) {
  const Xyz::ConstPtr src = to_pcl(source.points), tgt = to_pcl(target.points);  // untimed
  std::vector<TimedRun> rows;
  for (const std::string& m : methods) {
    if (m == "ndt") {
      for (const bool tutorial : {true, false}) {
        rows.push_back(time_registration(
            "pcl", m,
            tutorial ? "NormalDistributionsTransform, tutorial eps 0.01 m^2"
                     : "NormalDistributionsTransform, eps as the others",
            1, params.runs, [&]() { return run_ndt(src, tgt, params, tutorial); }));
      }
      continue;
    }
    auto run = [&]() {
      if (m == "icp") return run_icp(src, tgt, params);
      if (m == "plane") return run_plane(src, tgt, params);
      return run_gicp(src, tgt, params);
    };
    rows.push_back(time_registration("pcl", m, variant_of(m), 1, params.runs, run));
  }
  return rows;
}

KdTreeTiming time_pcl_kdtree(const std::vector<Eigen::Vector3d>& tree_points,
                             const std::vector<Eigen::Vector3d>& queries, int k, int runs) {
  const Xyz::ConstPtr cloud = to_pcl(tree_points), query_cloud = to_pcl(queries);
  KdTreeTiming t;
  t.build_ms = median(time_runs(runs, [&]() {
                        pcl::KdTreeFLANN<pcl::PointXYZ> tree;
                        tree.setInputCloud(cloud);
                        return 0;
                      }).ms);

  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  // Buffers outside the loops: PCL's API resizes them, so reusing them avoids timing malloc.
  pcl::Indices idx;
  std::vector<float> sq;
  auto nn1 = time_runs(runs, [&]() {
    double sum = 0.0;
    for (const pcl::PointXYZ& q : *query_cloud) {
      if (tree.nearestKSearch(q, 1, idx, sq) > 0) sum += sq[0];
    }
    return sum;
  });
  t.nn1_ms = median(nn1.ms);
  t.nn1_sum_sq = nn1.outcomes.back();

  auto knn = time_runs(runs, [&]() {
    double sum = 0.0;
    for (const pcl::PointXYZ& q : *cloud) {
      const int n = tree.nearestKSearch(q, k, idx, sq);
      for (int j = 0; j < n; ++j) sum += sq[j];
    }
    return sum;
  });
  t.knn_ms = median(knn.ms);
  t.knn_sum_sq = knn.outcomes.back();
  return t;
}

}  // namespace georeg::bench
