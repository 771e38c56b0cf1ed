#pragma once
// A pose graph on SE(3) solved by Gauss-Newton: relative-pose edges (odometry, loop closures)
// and absolute-pose priors (GNSS/INS), each weighted by its information matrix (Grisetti et al.
// 2010, "A tutorial on graph-based SLAM", eqs. 22-30, on the manifold with right perturbations
// T_i <- T_i exp(d_i), d = [rotation, translation]).
//
// Residuals (Barfoot 2017, sec. 7.3.4):
//   edge  (i, j, Z_ij):  e = Log(Z_ij^-1 T_i^-1 T_j),   de/dd_j = Jr^-1(e),
//                                                       de/dd_i = -Jr^-1(e) Ad(T_j^-1 T_i)
//   prior (i, P_i):      e = Log(P_i^-1 T_i),           de/dd_i = Jr^-1(e)
// cost = 1/2 sum e^T Omega e. The normal equations are sparse (6x6 blocks) and solved by a
// sparse Cholesky (Eigen SimplicialLDLT). With no prior the first pose is held at its initial value
// (the gauge); a singular system is a result (termination Singular), never an exception.

#include "core/se3.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace georeg::registration {

struct PoseGraphEdge {
  std::size_t i = 0, j = 0;
  Eigen::Isometry3d T_i_j = Eigen::Isometry3d::Identity();  ///< measured pose of j in frame i
  Matrix6d information = Matrix6d::Identity();              ///< of a right perturbation of T_i_j
};

struct PoseGraphPrior {
  std::size_t i = 0;
  Eigen::Isometry3d T_world_i = Eigen::Isometry3d::Identity();
  Matrix6d information = Matrix6d::Identity();  ///< of a right perturbation of T_world_i
};

struct PoseGraphOptions {
  int max_iterations = 20;
  double step_eps = 1e-8;  ///< stop when the largest increment component is below this [rad, m]

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct PoseGraphResult {
  enum class Termination { Converged, MaxIterations, Singular };
  std::vector<Eigen::Isometry3d> poses;  ///< T_world_i
  bool converged = false;
  int iterations = 0;
  Termination termination = Termination::MaxIterations;
  double initial_cost = 0.0, final_cost = 0.0;  ///< 1/2 sum e^T Omega e
  std::string message;
};

/// Residual e and the Jacobians of an edge (exposed so tests check them numerically).
void pose_graph_edge_residual(const Eigen::Isometry3d& T_i, const Eigen::Isometry3d& T_j,
                              const Eigen::Isometry3d& T_i_j, Vector6d& e, Matrix6d& J_i, Matrix6d& J_j);
/// Residual and Jacobian of a prior.
void pose_graph_prior_residual(const Eigen::Isometry3d& T_i, const Eigen::Isometry3d& P_i, Vector6d& e,
                               Matrix6d& J_i);

/// Solves the graph from `initial` poses. Throws std::invalid_argument for bad options, an empty
/// graph, or an edge/prior naming a pose that does not exist.
PoseGraphResult optimise_pose_graph(const std::vector<Eigen::Isometry3d>& initial,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<PoseGraphPrior>& priors,
                                    const PoseGraphOptions& options = {});

}  // namespace georeg::registration
