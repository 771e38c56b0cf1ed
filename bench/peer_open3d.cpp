// Open3D 0.16 peer (legacy geometry::PointCloud pipeline, double precision like georeg). Every
// Open3D header of the benchmark lives in this one file.

#include "bench/peer.hpp"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/GeneralizedICP.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include <omp.h>

#include <stdexcept>

namespace georeg::bench {
namespace {

namespace o3g = open3d::geometry;
namespace o3r = open3d::pipelines::registration;

// Open3D stops on the change between iterations of fitness (inlier fraction) and inlier RMSE [m],
// not on the pose increment, so no setting equals georeg's 1e-5 rad / 1e-5 m. We keep Open3D's
// defaults (1e-6 and 1e-6 m), which stop at least as late as a 1e-5 m increment would.
o3r::ICPConvergenceCriteria criteria(const BenchParams& p) {
  return o3r::ICPConvergenceCriteria(1e-6, 1e-6, p.max_iterations);
}

RunOutcome run_once(const o3g::PointCloud& src, const o3g::PointCloud& tgt,
                    const std::string& method, const BenchParams& p) {
  const auto s = src.VoxelDownSample(p.voxel_size);
  const auto t = tgt.VoxelDownSample(p.voxel_size);
  const o3g::KDTreeSearchParamKNN knn(p.num_neighbors);
  const Eigen::Matrix4d init = Eigen::Matrix4d::Identity();
  o3r::RegistrationResult r;
  if (method == "icp") {
    r = o3r::RegistrationICP(*s, *t, p.max_correspondence_distance, init,
                             o3r::TransformationEstimationPointToPoint(false), criteria(p));
  } else if (method == "plane") {
    t->EstimateNormals(knn);  // point-to-plane reads target normals only
    r = o3r::RegistrationICP(*s, *t, p.max_correspondence_distance, init,
                             o3r::TransformationEstimationPointToPlane(), criteria(p));
  } else {
    // GICP builds Segal's plane-regularised covariances diag(epsilon, 1, 1) from the normals of
    // both clouds (EstimateCovariances would give raw, unregularised ones instead). Without
    // normals it estimates them itself with a hard-coded KNN 20; we do it explicitly so k is ours.
    s->EstimateNormals(knn);
    t->EstimateNormals(knn);
    r = o3r::RegistrationGeneralizedICP(*s, *t, p.max_correspondence_distance, init,
                                        o3r::TransformationEstimationForGeneralizedICP(1e-3),
                                        criteria(p));
  }
  RunOutcome out;
  out.T_target_source = r.transformation_;
  out.source_points = s->points_.size();
  out.target_points = t->points_.size();
  return out;
}

/// Open3D's RegistrationResult has no iteration count, but RegistrationICP logs one debug line
/// "ICP Iteration #i" per transformation estimate: count them on an extra, untimed run (the
/// timed runs stay at the default verbosity so logging costs them nothing).
int count_iterations(const o3g::PointCloud& src, const o3g::PointCloud& tgt,
                     const std::string& method, const BenchParams& p) {
  namespace ou = open3d::utility;
  int count = 0;
  ou::Logger& logger = ou::Logger::GetInstance();
  const ou::VerbosityLevel level = logger.GetVerbosityLevel();
  logger.SetPrintFunction([&count](const std::string& line) {
    if (line.find("ICP Iteration #") != std::string::npos) ++count;
  });
  logger.SetVerbosityLevel(ou::VerbosityLevel::Debug);
  run_once(src, tgt, method, p);
  logger.SetVerbosityLevel(level);
  logger.ResetPrintFunction();
  return count;
}

const char* variant_of(const std::string& method) {
  if (method == "icp") return "RegistrationICP + PointToPoint";
  if (method == "plane") return "RegistrationICP + PointToPlane";
  if (method == "gicp") return "RegistrationGeneralizedICP";
  throw std::invalid_argument("open3d: unsupported method '" + method + "'");
}

}  // namespace

std::vector<TimedRun> run_open3d(const io::PointCloud& source, const io::PointCloud& target,
                                 const std::vector<std::string>& methods,
                                 const std::vector<int>& threads, const BenchParams& params) {
  // Untimed conversion: Open3D stores the same std::vector<Eigen::Vector3d> as georeg.
  o3g::PointCloud src, tgt;
  src.points_ = source.points;
  tgt.points_ = target.points;

  const int saved_threads = omp_get_max_threads();
  std::vector<TimedRun> rows;
  for (const std::string& m : methods) {
    const char* variant = variant_of(m);
    for (const int n : threads) {
      omp_set_num_threads(n);
      TimedRun row = time_registration("open3d", m, variant, n, params.runs,
                                       [&]() { return run_once(src, tgt, m, params); });
      row.iterations = count_iterations(src, tgt, m, params);
      rows.push_back(std::move(row));
    }
  }
  omp_set_num_threads(saved_threads);
  return rows;
}

}  // namespace georeg::bench
