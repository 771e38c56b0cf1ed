// Boresight and lever-arm self-calibration from overlapping passes: see the header for the model
// (Skaloud & Lichti 2006; Glennie 2012), the correspondence scheme and the observability rule.

#include "pipeline/georeferencing/boresight_calibration.hpp"

#include "pipeline/georeferencing/georeference.hpp"
#include "registration/preprocess/covariance.hpp"
#include "registration/search/kdtree.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace georeg::pipeline {

namespace {

using detail::CalibrationObservation;

void require(bool ok, const std::string& field, double value, const std::string& expected) {
  if (ok) return;
  std::ostringstream m;
  m << "BoresightCalibrationOptions." << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(m.str());
}

/// R = Rz(yaw) Ry(pitch) Rx(roll) written out (ScannerCalibration's convention), templated for Jets.
template <typename T>
void boresight_matrix(const T* rpy, T R[3][3]) {
  using std::cos;
  using std::sin;
  const T cr = cos(rpy[0]), sr = sin(rpy[0]), cp = cos(rpy[1]), sp = sin(rpy[1]), cy = cos(rpy[2]),
          sy = sin(rpy[2]);
  R[0][0] = cy * cp; R[0][1] = cy * sp * sr - sy * cr; R[0][2] = cy * sp * cr + sy * sr;
  R[1][0] = sy * cp; R[1][1] = sy * sp * sr + cy * cr; R[1][2] = sy * sp * cr - cy * sr;
  R[2][0] = -sp;     R[2][1] = cp * sr;                R[2][2] = cp * cr;
}

/// r = n . (p_world_i - mean_m p_world_m) over j's neighbourhood m (the plane's centroid: k times
/// less noise than j alone, and no nearest-neighbour selection bias along the normal). Each world
/// point is R_m (R(theta) p_m + l) + t_m, so with R(theta) common the residual is linear in the
/// entries of R(theta) and l:
///     r = sum_ab R_ab D_ab + w . l + c,   D = (R_i^T n) p_i^T - mean_m (R_m^T n) p_m^T,
///     w = R_i^T n - mean_m R_m^T n,       c = n . (t_i - mean_m t_m),
/// 13 numbers per residual, world translations only as double differences (UTM-safe).
struct PairCost {
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  double c = 0.0;

  template <typename T>
  bool operator()(const T* theta, T* residual) const {
    T R[3][3];
    boresight_matrix(theta, R);
    T r = T(c);
    for (int a = 0; a < 3; ++a) {
      r += w[a] * theta[3 + a];
      for (int b = 0; b < 3; ++b) r += D(a, b) * R[a][b];
    }
    residual[0] = r;
    return true;
  }
};

/// The cost of point i against the plane (normal n) through the centroid of plane[0..count).
ceres::CostFunction* make_cost(const CalibrationObservation& i, const CalibrationObservation* const* plane,
                               std::size_t count, const Eigen::Vector3d& n) {
  auto* cost = new PairCost;
  const Eigen::Vector3d ni = i.R_world_body.transpose() * n;
  cost->D = ni * i.p_scanner.transpose();
  cost->w = ni;
  const double share = 1.0 / static_cast<double>(count);
  for (std::size_t m = 0; m < count; ++m) {
    const Eigen::Vector3d nm = plane[m]->R_world_body.transpose() * n;
    cost->D -= share * nm * plane[m]->p_scanner.transpose();
    cost->w -= share * nm;
    cost->c += share * n.dot(i.t_world_body - plane[m]->t_world_body);
  }
  return new ceres::AutoDiffCostFunction<PairCost, 1, 6>(cost);
}

struct PassObservations {
  std::vector<CalibrationObservation> obs;
  std::vector<Eigen::Vector3d> world;     ///< at the current theta
  std::vector<Eigen::Vector3d> normal;    ///< of each point's neighbourhood; zero if not planar
  std::vector<std::uint32_t> neighbours;  ///< k per point (flat), the first neighbour_count[i] valid
  std::vector<std::uint8_t> neighbour_count;
  std::size_t k = 0;

  /// The cost of observation `at` of another pass against point j's plane in this pass.
  ceres::CostFunction* cost(const CalibrationObservation& at, std::size_t j) const {
    const CalibrationObservation* plane[256];
    const std::size_t count = neighbour_count[j];
    for (std::size_t m = 0; m < count; ++m) plane[m] = &obs[neighbours[j * k + m]];
    return make_cost(at, plane, count, normal[j]);
  }
};

/// Voxel-subsampled observations of one pass (first point per voxel, voxels in the world with the
/// initial calibration): nearby points add little geometry but cost a residual each.
PassObservations collect(const CalibrationPass& pass, const ScannerCalibration& initial,
                         const BoresightCalibrationOptions& o) {
  GeoreferenceOptions go;
  go.min_range_m = o.min_range_m;
  go.max_range_m = o.max_range_m;
  const Georeferencer g(pass.trajectory, initial.T_body_scanner(), go);
  PassObservations out;
  std::unordered_set<std::uint64_t> voxels;
  GeoreferencedFrame frame;
  bool have_ref = false;
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  for (const io::PointCloud& cloud : pass.frames) {
    g.georeference(cloud, nullptr, frame);
    for (std::size_t k = 0; k < frame.world.size(); ++k) {
      if (!have_ref) ref = frame.world[k], have_ref = true;
      const Eigen::Vector3d q = ((frame.world[k] - ref) / o.voxel_m).array().floor();
      const auto key = [](double v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + (1 << 20)) & 0x1FFFFF; };
      if (!voxels.insert(key(q.x()) | key(q.y()) << 21 | key(q.z()) << 42).second) continue;
      const Eigen::Isometry3d T = g.T_world_body(frame.time[k]);
      out.obs.push_back({cloud.points[frame.source_index[k]], T.linear(), T.translation()});
    }
  }
  return out;
}

void update_geometry(PassObservations& pass, const CalibrationVector& theta, const BoresightCalibrationOptions& o,
                     std::unique_ptr<registration::KdTree>& tree) {
  const Eigen::Isometry3d T_bs = from_vector(theta).T_body_scanner();
  pass.world.resize(pass.obs.size());
  for (std::size_t i = 0; i < pass.obs.size(); ++i) {
    const CalibrationObservation& ob = pass.obs[i];
    pass.world[i] = ob.R_world_body * (T_bs * ob.p_scanner) + ob.t_world_body;
  }
  tree = std::make_unique<registration::KdTree>(pass.world);
  pass.normal.assign(pass.world.size(), Eigen::Vector3d::Zero());
  const std::size_t k = static_cast<std::size_t>(o.num_neighbors);
  pass.k = k;
  pass.neighbours.assign(k * pass.world.size(), 0);
  pass.neighbour_count.assign(pass.world.size(), 0);
  std::vector<std::uint32_t> idx(k);
  std::vector<double> d2(k);
  const double max_sq = 4.0 * o.voxel_m * o.voxel_m * o.num_neighbors;  // a neighbourhood, not a street
  for (std::size_t i = 0; i < pass.world.size(); ++i) {
    const std::size_t found = tree->knn(pass.world[i], k, idx.data(), d2.data(), max_sq);
    if (found < 5) continue;
    const Eigen::Matrix3d cov = registration::neighbourhood_covariance(pass.world, pass.world[i], idx.data(), found);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Eigen::Vector3d ev = es.eigenvalues();  // ascending
    if (ev[1] <= 0.0 || ev[0] > o.max_planarity * ev[1]) continue;
    pass.normal[i] = es.eigenvectors().col(0);
    std::copy(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(found), pass.neighbours.begin() + i * k);
    pass.neighbour_count[i] = static_cast<std::uint8_t>(found);
  }
}

struct Correspondence {
  std::size_t pass_i, i, pass_j, j;
  Eigen::Vector3d n;
};

/// Pairs every point of each pass with the plane of its nearest neighbour in every other pass,
/// within `gate`, both neighbourhoods planar and their normals within `min_normal_cos`: the
/// normal-compatibility rejector drops edge and occlusion-border pairs, whose residuals are not
/// noise but geometry (a wall point against a rib's side) and would bias the lever arm.
std::vector<Correspondence> correspond(const std::vector<PassObservations>& passes,
                                       const std::vector<std::unique_ptr<registration::KdTree>>& trees, double gate,
                                       double min_normal_cos) {
  std::vector<Correspondence> out;
  for (std::size_t a = 0; a < passes.size(); ++a)
    for (std::size_t b = 0; b < passes.size(); ++b) {
      if (a == b) continue;
      for (std::size_t i = 0; i < passes[a].world.size(); ++i) {
        std::uint32_t j = 0;
        double d2 = 0.0;
        if (!trees[b]->nearest(passes[a].world[i], j, d2, gate * gate)) continue;
        const Eigen::Vector3d& n = passes[b].normal[j];
        if (n.squaredNorm() == 0.0 || std::abs(n.dot(passes[a].normal[i])) < min_normal_cos) continue;
        out.push_back({a, i, b, j, n});
      }
    }
  return out;
}

/// IRLS weight of the Cauchy kernel, rho'(s) with s = r^2 (Ceres' CauchyLoss): what the robust
/// solve gives each residual, reused for N and sigma0 so they describe the same adjustment.
double cauchy_weight(double r, double scale) { return 1.0 / (1.0 + (r * r) / (scale * scale)); }

struct Normal {
  CalibrationMatrix N = CalibrationMatrix::Zero();  ///< sum w J^T J
  double sigma0 = 0.0, rmse = 0.0;
};

/// Residual and, if `jacobian`, its gradient from a cost (takes ownership).
double evaluate(ceres::CostFunction* raw, const CalibrationVector& theta, Eigen::Matrix<double, 1, 6>* jacobian) {
  const std::unique_ptr<ceres::CostFunction> cost(raw);
  const double* parameters[1] = {theta.data()};
  double r = 0.0;
  double J[6];
  double* jacobians[1] = {J};
  cost->Evaluate(parameters, &r, jacobian ? jacobians : nullptr);
  if (jacobian)
    for (int k = 0; k < 6; ++k) (*jacobian)(0, k) = J[k];
  return r;
}

Normal normal_equations(const std::vector<Correspondence>& cs, const std::vector<PassObservations>& passes,
                        const CalibrationVector& theta, double scale) {
  Normal out;
  double wrr = 0.0, rr = 0.0;
  Eigen::Matrix<double, 1, 6> J;
  for (const Correspondence& c : cs) {
    const double r = evaluate(passes[c.pass_j].cost(passes[c.pass_i].obs[c.i], c.j), theta, &J);
    const double w = cauchy_weight(r, scale);
    out.N += w * J.transpose() * J;
    wrr += w * r * r;
    rr += r * r;
  }
  const double n = static_cast<double>(cs.size());
  out.sigma0 = cs.size() > 6 ? std::sqrt(wrr / (n - 6.0)) : 0.0;
  out.rmse = cs.empty() ? 0.0 : std::sqrt(rr / n);
  return out;
}

/// The rule of the header comment: drop (from `keep`) parameters whose diagonal sigma or full sigma
/// is too large, or that dominate a null direction of the unit-diagonal information matrix.
std::array<bool, 6> observable_subset(const CalibrationMatrix& N, double sigma0, std::array<bool, 6> keep,
                                      const BoresightCalibrationOptions& o) {
  const auto max_sigma = [&o](int k) { return k < 3 ? o.max_sigma_rad : o.max_sigma_m; };
  for (int k = 0; k < 6; ++k)  // sqrt(1 / N_kk) is a lower bound of the full sigma
    if (keep[k] && !(N(k, k) > 0.0 && sigma0 * sigma0 / N(k, k) <= max_sigma(k) * max_sigma(k))) keep[k] = false;
  for (;;) {
    std::vector<int> s;
    for (int k = 0; k < 6; ++k)
      if (keep[k]) s.push_back(k);
    if (s.empty()) return keep;
    const int m = static_cast<int>(s.size());
    Eigen::MatrixXd C(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) C(a, b) = N(s[a], s[b]) / std::sqrt(N(s[a], s[a]) * N(s[b], s[b]));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
    if (es.eigenvalues()[0] < o.min_relative_eigenvalue * es.eigenvalues()[m - 1]) {
      int worst = 0;
      es.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
      keep[s[worst]] = false;
      continue;
    }
    Eigen::MatrixXd Ns(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) Ns(a, b) = N(s[a], s[b]);
    const Eigen::MatrixXd Q = Ns.inverse();
    int worst = -1;
    double worst_ratio = 1.0;
    for (int a = 0; a < m; ++a) {
      const double ratio = sigma0 * std::sqrt(Q(a, a)) / max_sigma(s[a]);
      if (ratio > worst_ratio) worst_ratio = ratio, worst = a;
    }
    if (worst < 0) return keep;
    keep[s[worst]] = false;
  }
}

/// Adds every correspondence's cost (Cauchy-robustified) to `problem`, parameters outside
/// `estimated` held constant: the problem of the solve and of its covariance alike.
void add_calibration_problem(const std::vector<Correspondence>& cs, const std::vector<PassObservations>& passes,
                             const std::array<bool, 6>& estimated, double robust_scale_m, CalibrationVector& theta,
                             ceres::Problem& problem) {
  ceres::LossFunction* loss = new ceres::CauchyLoss(robust_scale_m);  // owned by the problem
  for (const Correspondence& c : cs)
    problem.AddResidualBlock(passes[c.pass_j].cost(passes[c.pass_i].obs[c.i], c.j), loss, theta.data());
  std::vector<int> fixed;
  for (int k = 0; k < 6; ++k)
    if (!estimated[k]) fixed.push_back(k);
  if (fixed.size() == 6) {
    problem.SetParameterBlockConstant(theta.data());
  } else if (!fixed.empty()) {
    problem.SetManifold(theta.data(), new ceres::SubsetManifold(6, fixed));
  }
}

/// One Ceres solve over the correspondences, parameters outside `estimated` held constant.
ceres::Solver::Summary solve(const std::vector<Correspondence>& cs, const std::vector<PassObservations>& passes,
                             const std::array<bool, 6>& estimated, const BoresightCalibrationOptions& o,
                             CalibrationVector& theta, ceres::Problem& problem) {
  add_calibration_problem(cs, passes, estimated, o.robust_scale_m, theta, problem);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_solver_iterations;
  so.num_threads = o.threads;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return summary;
}

}  // namespace

void BoresightCalibrationOptions::validate() const {
  require(voxel_m > 0.0 && std::isfinite(voxel_m), "voxel_m", voxel_m, "> 0");
  require(min_range_m >= 0.0, "min_range_m", min_range_m, ">= 0");
  require(max_range_m > min_range_m, "max_range_m", max_range_m, "> min_range_m");
  require(num_neighbors >= 5 && num_neighbors <= 255, "num_neighbors", num_neighbors, "in [5, 255]");
  require(max_planarity > 0.0 && max_planarity <= 1.0, "max_planarity", max_planarity, "in (0, 1]");
  require(initial_gate_m > 0.0, "initial_gate_m", initial_gate_m, "> 0");
  require(final_gate_m > 0.0 && final_gate_m <= initial_gate_m, "final_gate_m", final_gate_m, "in (0, initial_gate_m]");
  require(max_normal_angle_rad > 0.0 && max_normal_angle_rad <= 1.5707963267948966, "max_normal_angle_rad",
          max_normal_angle_rad, "in (0, pi/2]");
  require(robust_scale_m > 0.0, "robust_scale_m", robust_scale_m, "> 0");
  require(max_outer_iterations >= 1, "max_outer_iterations", max_outer_iterations, ">= 1");
  require(max_solver_iterations >= 1, "max_solver_iterations", max_solver_iterations, ">= 1");
  require(convergence_rad > 0.0, "convergence_rad", convergence_rad, "> 0");
  require(convergence_m > 0.0, "convergence_m", convergence_m, "> 0");
  require(min_relative_eigenvalue > 0.0 && min_relative_eigenvalue < 1.0, "min_relative_eigenvalue",
          min_relative_eigenvalue, "in (0, 1)");
  require(max_sigma_rad > 0.0, "max_sigma_rad", max_sigma_rad, "> 0");
  require(max_sigma_m > 0.0, "max_sigma_m", max_sigma_m, "> 0");
  require(threads >= 1, "threads", threads, ">= 1");
}

const std::array<std::string, 6>& calibration_parameter_names() {
  static const std::array<std::string, 6> names = {"boresight_roll", "boresight_pitch", "boresight_yaw",
                                                   "lever_arm_x",    "lever_arm_y",     "lever_arm_z"};
  return names;
}

CalibrationVector to_vector(const ScannerCalibration& c) {
  CalibrationVector v;
  v << c.boresight_rpy_rad, c.lever_arm_m;
  return v;
}

ScannerCalibration from_vector(const CalibrationVector& theta) {
  ScannerCalibration c;
  c.boresight_rpy_rad = theta.head<3>();
  c.lever_arm_m = theta.tail<3>();
  return c;
}

double detail::pair_residual(const CalibrationObservation& i, const CalibrationObservation& j,
                             const Eigen::Vector3d& n, const CalibrationVector& theta,
                             Eigen::Matrix<double, 1, 6>* jacobian) {
  const CalibrationObservation* plane[1] = {&j};
  return evaluate(make_cost(i, plane, 1, n), theta, jacobian);
}

namespace {

/// A calibration run: the result being filled, the passes' observations and their k-d trees.
struct CalibrationRun {
  const BoresightCalibrationOptions& options;
  std::chrono::steady_clock::time_point start;
  BoresightCalibrationResult res;
  std::vector<PassObservations> obs;
  std::vector<std::unique_ptr<registration::KdTree>> trees;
  std::array<bool, 6> estimated;
  std::vector<Correspondence> cs;

  /// The result with its termination reason, calibration, validity and run time.
  BoresightCalibrationResult finish(std::string why) {
    res.termination = std::move(why);
    res.calibration = from_vector(res.theta);
    res.calibration.boresight_sigma_rad = res.sigma.head<3>();
    res.calibration.lever_arm_sigma_m = res.sigma.tail<3>();
    res.valid = res.converged && !res.degenerate && res.sigma.maxCoeff() > 0.0;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  }

  /// Each pass's voxel-subsampled observations; a reason to stop if one has too few.
  std::optional<std::string> collect_passes(const std::vector<CalibrationPass>& passes,
                                            const ScannerCalibration& initial) {
    for (const CalibrationPass& p : passes) {
      obs.push_back(collect(p, initial, options));
      res.observations += obs.back().obs.size();
      if (obs.back().obs.size() < static_cast<std::size_t>(options.num_neighbors)) {
        res.degenerate = true;
        return "degenerate: " + (p.name.empty() ? "pass " + std::to_string(obs.size() - 1) : p.name) + " has " +
               std::to_string(obs.back().obs.size()) + " usable points (range window, time)";
      }
    }
    trees.resize(obs.size());
    return std::nullopt;
  }

  /// Decides observability on the first round's geometry, before anything is fitted, so an
  /// unobservable parameter is never moved by noise (header comment).
  void decide_observability(const Normal& ne) {
    const std::array<bool, 6> obsv = observable_subset(ne.N, options.robust_scale_m, options.estimate, options);
    for (int k = 0; k < 6; ++k) {
      estimated[k] = obsv[k];
      if (options.estimate[k] && !obsv[k]) res.unobservable.push_back(calibration_parameter_names()[k]);
    }
    res.degenerate = !res.unobservable.empty();
  }

  /// Outer iterations: geometry at the current theta, correspondences within a gate shrinking
  /// geometrically to final_gate_m, one solve; until the step is small at the final gate. A reason
  /// to stop if the passes do not overlap.
  std::optional<std::string> iterate() {
    estimated = options.estimate;
    const double shrink = std::pow(options.final_gate_m / options.initial_gate_m,
                                   1.0 / std::max(1, std::min(options.max_outer_iterations - 1, 4)));
    double gate = options.initial_gate_m;
    for (int it = 0; it < options.max_outer_iterations; ++it) {
      for (std::size_t p = 0; p < obs.size(); ++p) update_geometry(obs[p], res.theta, options, trees[p]);
      cs = correspond(obs, trees, gate, std::cos(options.max_normal_angle_rad));
      res.iterations = it + 1;
      res.correspondences = cs.size();
      if (cs.size() < 6) {
        res.degenerate = true;
        return "degenerate: " + std::to_string(cs.size()) + " correspondences between the passes (no overlap?)";
      }
      const Normal ne = normal_equations(cs, obs, res.theta, options.robust_scale_m);
      if (it == 0) {
        res.initial_rmse_m = ne.rmse;
        decide_observability(ne);
      }
      const CalibrationVector before = res.theta;
      ceres::Problem problem;
      solve(cs, obs, estimated, options, res.theta, problem);
      const CalibrationVector step = res.theta - before;
      gate = std::max(options.final_gate_m, gate * shrink);
      if (step.head<3>().cwiseAbs().maxCoeff() < options.convergence_rad &&
          step.tail<3>().cwiseAbs().maxCoeff() < options.convergence_m && gate <= options.final_gate_m) {
        res.converged = true;
        break;
      }
    }
    return std::nullopt;
  }

  /// sigma0, RMSE, information and observability at the solution, on the last correspondences.
  Normal final_statistics() {
    const Normal ne = normal_equations(cs, obs, res.theta, options.robust_scale_m);
    res.sigma0_m = ne.sigma0;
    res.final_rmse_m = ne.rmse;
    res.information = ne.sigma0 > 0.0 ? CalibrationMatrix(ne.N / (ne.sigma0 * ne.sigma0)) : ne.N;
    res.observable = observable_subset(ne.N, options.robust_scale_m, {true, true, true, true, true, true}, options);
    res.estimated = estimated;
    return ne;
  }

  /// Covariance by Ceres (robustified Jacobian, as the solve weighted it), scaled by sigma0^2;
  /// false if nothing is estimated or Ceres cannot compute it.
  bool covariance(double sigma0) {
    ceres::Problem problem;
    add_calibration_problem(cs, obs, estimated, options.robust_scale_m, res.theta, problem);
    if (std::find(estimated.begin(), estimated.end(), true) == estimated.end()) return false;
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.num_threads = options.threads;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{res.theta.data(), res.theta.data()}};
    if (!cov.Compute(blocks, &problem)) return false;
    CalibrationMatrix C;
    cov.GetCovarianceBlock(res.theta.data(), res.theta.data(), C.data());  // row-major; C is symmetric
    res.covariance = sigma0 * sigma0 * C;
    return true;
  }

  /// Sigmas and correlations from the covariance (a zero sigma leaves its correlations 0, 1 on the diagonal).
  void sigmas_and_correlations() {
    for (int k = 0; k < 6; ++k) res.sigma[k] = std::sqrt(std::max(0.0, res.covariance(k, k)));
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        res.correlation(a, b) = res.sigma[a] > 0.0 && res.sigma[b] > 0.0
                                    ? res.covariance(a, b) / (res.sigma[a] * res.sigma[b]) : (a == b ? 1.0 : 0.0);
  }

  std::string termination(bool have_cov) const {
    std::ostringstream why;
    why << (res.converged ? "converged" : "outer iteration limit") << " after " << res.iterations << " rounds";
    if (!have_cov) why << "; covariance not computed";
    if (res.degenerate) {
      why << "; degenerate: not observable from these passes (held at initial):";
      for (const std::string& n : res.unobservable) why << ' ' << n;
    }
    return why.str();
  }
};

}  // namespace

BoresightCalibrationResult calibrate_boresight(const std::vector<CalibrationPass>& passes,
                                               const ScannerCalibration& initial,
                                               const BoresightCalibrationOptions& options) {
  options.validate();
  initial.validate();
  CalibrationRun run{options, std::chrono::steady_clock::now(), {}, {}, {}, {}, {}};
  run.res.theta = to_vector(initial);
  run.res.calibration = initial;
  if (passes.size() < 2) {
    run.res.degenerate = true;
    for (int k = 0; k < 6; ++k)
      if (options.estimate[k]) run.res.unobservable.push_back(calibration_parameter_names()[k]);
    return run.finish("degenerate: " + std::to_string(passes.size()) +
                      " pass(es); relative calibration needs >= 2 overlapping passes");
  }
  if (const std::optional<std::string> stop = run.collect_passes(passes, initial)) return run.finish(*stop);
  if (const std::optional<std::string> stop = run.iterate()) return run.finish(*stop);
  const Normal ne = run.final_statistics();
  const bool have_cov = run.covariance(ne.sigma0);
  run.sigmas_and_correlations();
  return run.finish(run.termination(have_cov));
}

}  // namespace georeg::pipeline
