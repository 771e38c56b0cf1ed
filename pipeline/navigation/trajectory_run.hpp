#pragma once
// `georeg trajectory` as one call: the 3-D INS/GNSS/odometer filter or a planar model (and the
// RTS smoother) on the streams a trajectory configuration names (trajectory_config.hpp), written
// as the trajectory file (georeg CSV with velocities and sigmas, or poses only for .tum / .txt /
// .kitti) in the requested world frame, the per-update test log and, with variance-component
// estimation, its CSV.

#include "pipeline/navigation/planar_run.hpp"
#include "pipeline/navigation/trajectory_config.hpp"
#include "trajectory/ins/ins_filter.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace georeg::pipeline {

struct TrajectoryJob {
  std::string config;                  ///< the YAML
  std::vector<std::string> overrides;  ///< "key.path=value", applied to the YAML
  std::string model;                   ///< ins | planar-straight | planar-circle | planar-kinematic; empty: the YAML's
  std::string out;                     ///< trajectory file, format by extension
  std::string tests_log;               ///< per-update test log; empty: OUT with .tests.csv
  std::string frame = "local";         ///< local (ENU at the first fix) | utm (its standard zone) | EPSG:326zz / 327zz
  bool smooth = false;                 ///< RTS smoother after the forward filter
};

struct TrajectoryRun {
  TrajectoryConfig config;
  std::optional<trajectory::InsSolution> ins;  ///< model ins
  std::optional<PlanarRun> planar;             ///< a planar model
  std::vector<std::string> written;            ///< the files written, trajectory first
};

/// The output world frame of `frame` (see TrajectoryJob::frame) for a run whose first fix is `origin`.
trajectory::WorldFrame output_frame(const std::string& frame, const trajectory::Geodetic& origin);

/// Runs the job; `progress` gets the forward filter's fraction done (INS only).
TrajectoryRun run_trajectory(const TrajectoryJob& job, const std::function<void(double)>& progress = {});

/// The summary `georeg trajectory` prints: epochs, per-sensor test counts, final sigmas and
/// calibration states, variance factors, files written.
std::string summary_text(const TrajectoryJob& job, const TrajectoryRun& run);

}  // namespace georeg::pipeline
