#pragma once
// `georeg trajectory --model planar-straight|planar-circle|planar-kinematic`: the planar
// models (trajectory/planar/planar_models.hpp) on the streams of a trajectory configuration: GNSS
// positions (east, north of the tangent frame, shifted by the configured or calibrated latency),
// odometer speed and the gyro's body-up rate, the last two corrected by the sensor calibration
// when the configuration ran one (`gnss.latency_s: auto`). A planar model knows no roll, pitch or
// height: rows carry roll = pitch = 0 (the model's level-vehicle assumption) and the fixes' own
// height, interpolated, without a sigma.

#include "pipeline/navigation/trajectory_config.hpp"
#include "trajectory/poses/navigation_solution.hpp"
#include "trajectory/planar/planar_filter.hpp"

#include <string>

namespace georeg::pipeline {

struct PlanarRun {
  trajectory::NavigationSolution solution;
  std::vector<trajectory::PlanarEpoch> epochs;  ///< the forward pass, with every update's tests
};

/// Parses "planar-straight" | "planar-circle" | "planar-kinematic"; throws std::invalid_argument.
trajectory::PlanarModelKind planar_model_from_cli(const std::string& name);

/// Runs the planar filter (and the RTS smoother if `smooth`) on `config`'s streams.
PlanarRun run_planar(const TrajectoryConfig& config, trajectory::PlanarModelKind kind, bool smooth);

/// The per-update test log of a planar run (trajectory/estimation/update_test_log.hpp).
void write_planar_test_log(const std::string& path, const PlanarRun& run);

}  // namespace georeg::pipeline
