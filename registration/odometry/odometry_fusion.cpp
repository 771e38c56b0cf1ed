#include "registration/odometry/odometry_fusion.hpp"

#include "core/options.hpp"

#include <cmath>
#include <stdexcept>

namespace georeg::registration {

void FusionOptions::validate() const {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(odometry_sigma_floor_rad)) throw std::invalid_argument("odometry_sigma_floor_rad must be > 0");
  if (!positive(odometry_sigma_floor_m)) throw std::invalid_argument("odometry_sigma_floor_m must be > 0");
  if (!positive(failed_sigma_rad)) throw std::invalid_argument("failed_sigma_rad must be > 0");
  if (!positive(failed_sigma_m)) throw std::invalid_argument("failed_sigma_m must be > 0");
  validate_as("graph", graph);
}

namespace {
Matrix6d diagonal_covariance(double sigma_rad, double sigma_m) {
  Vector6d d;
  d << Eigen::Vector3d::Constant(sigma_rad * sigma_rad), Eigen::Vector3d::Constant(sigma_m * sigma_m);
  return d.asDiagonal();
}
}  // namespace

std::vector<PoseGraphEdge> odometry_edges(const std::vector<OdometryFrame>& frames, const FusionOptions& options) {
  validate_as("FusionOptions", options);
  std::vector<PoseGraphEdge> edges;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    PoseGraphEdge e;
    e.i = k - 1;
    e.j = k;
    e.T_i_j = frames[k - 1].T_world_sensor.inverse() * frames[k].T_world_sensor;
    const bool usable = frames[k].registered && !frames[k].registration.degenerate && frames[k].covariance.allFinite() &&
                        frames[k].covariance.trace() > 0.0;
    const Matrix6d cov = usable ? Matrix6d(frames[k].covariance +
                                           diagonal_covariance(options.odometry_sigma_floor_rad, options.odometry_sigma_floor_m))
                                : diagonal_covariance(options.failed_sigma_rad, options.failed_sigma_m);
    e.information = cov.inverse();
    e.information = 0.5 * (e.information + e.information.transpose()).eval();
    edges.push_back(e);
  }
  return edges;
}

PoseGraphResult fuse_odometry_with_priors(const std::vector<OdometryFrame>& frames,
                                          const std::vector<PoseGraphPrior>& priors, const FusionOptions& options) {
  if (frames.empty()) throw std::invalid_argument("odometry fusion: no frames");
  std::vector<Eigen::Isometry3d> odom;
  odom.reserve(frames.size());
  for (const auto& f : frames) odom.push_back(f.T_world_sensor);
  if (priors.empty()) {
    validate_as("FusionOptions", options);
    PoseGraphResult r;
    r.poses = odom;
    r.converged = true;
    r.termination = PoseGraphResult::Termination::Converged;
    r.message = "no priors: odometry returned unchanged";
    return r;
  }
  const PoseGraphPrior& first = priors.front();
  if (first.i >= odom.size()) throw std::invalid_argument("odometry fusion: prior on frame " + std::to_string(first.i) +
                                                          " of " + std::to_string(odom.size()));
  const Eigen::Isometry3d T_world_odom = first.T_world_i * odom[first.i].inverse();
  std::vector<Eigen::Isometry3d> initial;
  initial.reserve(odom.size());
  for (const auto& T : odom) initial.push_back(T_world_odom * T);
  return optimise_pose_graph(initial, odometry_edges(frames, options), priors, options.graph);
}

}  // namespace georeg::registration
