#pragma once
// What the benchmark's translation units share: one timed run, the common parameters, the timing
// helper every implementation goes through, and the per-peer entry points. PCL and Open3D headers
// stay in their own .cpp (peer_pcl.cpp, peer_open3d.cpp): PCL alone costs ~1 min per translation
// unit here, and the two libraries' headers need not meet.

#include "bench/median.hpp"
#include "io/point_cloud.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace georeg::bench {

/// Settings shared by every implementation, so each compares like with like.
struct BenchParams {
  double voxel_size = 0.25;                  ///< [m] voxel-grid edge, both clouds
  double max_correspondence_distance = 1.0;  ///< [m] gate
  int num_neighbors = 20;                    ///< k for normals / covariances
  int max_iterations = 64;
  double ndt_resolution = 1.0;               ///< [m] NDT cell edge
  double rotation_eps = 1e-5;                ///< [rad] per-iteration increment to stop at
  double translation_eps = 1e-5;             ///< [m]
  int runs = 7;                              ///< timed runs after one warm-up
};

/// One (implementation, method, threads) cell of the table: median time of `runs` runs.
struct TimedRun {
  std::string implementation;  ///< "georeg", "pcl", "open3d"
  std::string method;          ///< georeg's method key: "icp", "plane", "gicp", "ndt"
  std::string variant;         ///< the peer's class / function, for the reader
  int threads = 1;
  double median_ms = 0.0;
  std::vector<double> run_ms;  ///< every timed run, in order
  int iterations = -1;         ///< -1: not reported by the implementation
  Eigen::Matrix4d T_target_source = Eigen::Matrix4d::Identity();  ///< of the last timed run
  std::size_t source_points = 0;  ///< after downsampling
  std::size_t target_points = 0;
  std::vector<std::pair<std::string, double>> stages_ms;  ///< median per stage (georeg only)
};

/// What one registration run hands back to the timing helper.
struct RunOutcome {
  Eigen::Matrix4d T_target_source = Eigen::Matrix4d::Identity();
  int iterations = -1;
  std::size_t source_points = 0;
  std::size_t target_points = 0;
  std::vector<std::pair<std::string, double>> stages_ms;
};


/// The one timing helper: one untimed warm-up (page faults, allocator and OpenMP pools), then
/// `runs` timed calls of `run` (a callable returning R). Returns the wall times [ms] and the
/// outcomes in run order.
template <class F>
auto time_runs(int runs, F&& run) {
  using R = decltype(run());
  struct Timed {
    std::vector<double> ms;
    std::vector<R> outcomes;
  } timed;
  run();
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    R outcome = run();
    const auto stop = std::chrono::steady_clock::now();
    timed.ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    timed.outcomes.push_back(std::move(outcome));
  }
  return timed;
}

/// Times a registration callable and fills the row; stage medians are taken stage by stage.
template <class F>
TimedRun time_registration(std::string implementation, std::string method, std::string variant,
                           int threads, int runs, F&& run) {
  auto timed = time_runs(runs, std::forward<F>(run));
  TimedRun row;
  row.implementation = std::move(implementation);
  row.method = std::move(method);
  row.variant = std::move(variant);
  row.threads = threads;
  row.run_ms = timed.ms;
  row.median_ms = median(timed.ms);
  const RunOutcome& last = timed.outcomes.back();
  row.iterations = last.iterations;
  row.T_target_source = last.T_target_source;
  row.source_points = last.source_points;
  row.target_points = last.target_points;
  for (std::size_t s = 0; s < last.stages_ms.size(); ++s) {
    std::vector<double> v;
    for (const RunOutcome& o : timed.outcomes) {
      if (s < o.stages_ms.size()) v.push_back(o.stages_ms[s].second);
    }
    row.stages_ms.emplace_back(last.stages_ms[s].first, median(v));
  }
  return row;
}

// --- peers ----------------------------------------------------------------------------------
// Each takes the raw full-resolution georeg clouds, converts them once (untimed), then times
// downsampling + normals/covariances + alignment from identity for each requested method.

/// Methods "icp", "plane", "gicp", "ndt". PCL 1.13's registration classes are single-threaded,
/// so there is no thread parameter: rows carry threads = 1.
std::vector<TimedRun> run_pcl(const io::PointCloud& source, const io::PointCloud& target,
                              const std::vector<std::string>& methods, const BenchParams& params);

/// Methods "icp", "plane", "gicp" (Open3D 0.16 has no NDT); one row per method and thread count
/// (set through omp_set_num_threads: Open3D's legacy pipelines use OpenMP).
std::vector<TimedRun> run_open3d(const io::PointCloud& source, const io::PointCloud& target,
                                 const std::vector<std::string>& methods,
                                 const std::vector<int>& threads, const BenchParams& params);

/// One KD-tree operation timed for one implementation.
struct KdTreeTiming {
  double build_ms = 0.0;
  double nn1_ms = 0.0;   ///< 1-NN of every query point
  double knn_ms = 0.0;   ///< k-NN of every tree point
  double nn1_sum_sq = 0.0;  ///< sums of the returned squared distances: same answers => same sums
  double knn_sum_sq = 0.0;
};

/// nanoflann (exact, leaf size 10) over `tree_points`: build, 1-NN of `queries`, k-NN of tree points.
KdTreeTiming time_nanoflann_kdtree(const std::vector<Eigen::Vector3d>& tree_points,
                                   const std::vector<Eigen::Vector3d>& queries, int k, int runs);

/// pcl::KdTreeFLANN<PointXYZ> over `tree_points`: build, 1-NN of `queries`, k-NN of tree points.
KdTreeTiming time_pcl_kdtree(const std::vector<Eigen::Vector3d>& tree_points,
                             const std::vector<Eigen::Vector3d>& queries, int k, int runs);

}  // namespace georeg::bench
