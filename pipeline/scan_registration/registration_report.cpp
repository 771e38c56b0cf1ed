#include "pipeline/scan_registration/registration_report.hpp"

namespace georeg::pipeline {

namespace {
template <typename Matrix>
nlohmann::json matrix_json(const Matrix& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < M.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

nlohmann::json registration_json(const registration::RegistrationResult& r,
                                 const registration::RegistrationOptions& o) {
  nlohmann::json j;
  j["T_target_source"] = matrix_json(r.T_target_source.matrix());
  j["valid"] = r.valid;
  j["reasons"] = r.reasons;
  j["notes"] = r.notes;
  j["converged"] = r.converged;
  j["termination"] = registration::to_string(r.termination);
  j["message"] = r.message;
  j["iterations"] = r.iterations;
  j["fitness"] = r.fitness;
  j["inlier_rmse"] = r.inlier_rmse;
  j["num_inliers"] = r.num_inliers;
  j["plane_rmse"] = r.plane_rmse;
  j["surface_noise"] = r.surface_noise;
  j["points"] = {{"source", r.num_source_points}, {"target", r.num_target_points}};
  j["final_cost"] = r.final_cost;
  j["information"] = matrix_json(r.information);
  j["covariance"] = matrix_json(r.covariance);
  j["sigma0"] = r.sigma0;
  j["degeneracy_ratio"] = r.degeneracy_ratio;
  j["degenerate"] = r.degenerate;
  j["origin"] = {r.origin.x(), r.origin.y(), r.origin.z()};
  nlohmann::json timing = nlohmann::json::object();
  double total = 0.0;
  for (const auto& [stage, ms] : r.timing_ms) {
    timing[stage] = ms;
    total += ms;
  }
  timing["total"] = total;
  j["timing_ms"] = timing;
  j["options"] = {
      {"method", registration::to_string(o.method)},
      {"optimizer", registration::to_string(o.optimizer)},
      {"neighbor_search", registration::to_string(o.neighbor_search)},
      {"pyramid_levels", o.pyramid_levels},
      {"voxel_size", o.voxel_size},
      {"max_correspondence_distance", o.max_correspondence_distance},
      {"initial_gate_factor", o.initial_gate_factor},
      {"num_neighbors", o.num_neighbors},
      {"ndt_resolution", o.ndt_resolution},
      {"kernel", registration::to_string(o.kernel.type)},
      {"kernel_scale", o.kernel.scale},
      {"max_iterations", o.max_iterations},
      {"threads", o.threads},
      {"validity",
       {{"min_fitness", o.validity.min_fitness},
        {"min_inliers", o.validity.min_inliers},
        {"max_plane_spread", o.validity.max_plane_spread},
        {"max_ndt_cell_fraction", o.validity.max_ndt_cell_fraction},
        {"min_ndt_cell_voxels", o.validity.min_ndt_cell_voxels}}},
  };
  return j;
}

nlohmann::json coarse_json(const registration::CoarseResult& r, const registration::CoarseOptions& o) {
  nlohmann::json j;
  j["method"] = r.method;
  j["solver"] = registration::to_string(r.solver);
  j["correspondences"] = r.num_correspondences;
  j["inliers"] = r.inliers.size();
  j["inlier_ratio"] = r.inlier_ratio();
  j["valid"] = r.valid;
  j["message"] = r.message;
  j["iterations"] = r.iterations;
  if (r.solver == registration::CoarseSolver::MaxCliqueTls) {
    j["clique_size"] = r.clique_size;
    j["clique_exact"] = r.clique_exact;
  }
  j["time_ms"] = r.time_ms;
  nlohmann::json timing = nlohmann::json::object();
  for (const auto& [stage, ms] : r.timing_ms) timing[stage] = ms;
  j["timing_ms"] = timing;
  j["T_target_source"] = matrix_json(r.T_target_source.matrix());
  j["options"] = {
      {"voxel_size", o.voxel_size},
      {"normal_radius", o.normal_radius},
      {"feature_radius", o.feature_radius},
      {"mutual", o.matching.mutual},
      {"ratio", o.matching.ratio},
      {"max_correspondences", o.max_correspondences},
      {"noise_bound", o.solver.noise_bound},
      {"min_inliers", o.solver.min_inliers},
      {"seed", o.solver.seed},
      {"threads", o.threads},
  };
  return j;
}

nlohmann::json targets_coarse_json(const registration::TargetAlignmentResult& r,
                                   const registration::TargetAlignmentOptions& o, const std::string& matching,
                                   const registration::TargetMatchingResult* m, double time_ms) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json j;
  j["method"] = "targets";
  j["matching"] = matching;
  j["correspondences"] = r.residuals.size();
  j["inliers"] = r.num_used;
  j["valid"] = r.valid;
  j["message"] = r.message;
  j["time_ms"] = time_ms;
  j["T_target_source"] = matrix_json(r.T_target_source.matrix());
  j["scale"] = r.scale;
  j["sigma0"] = r.sigma0;
  j["redundancy"] = r.redundancy;
  j["vtpv"] = r.vtpv;
  j["global_test"] = {{"lower", r.global_lower}, {"upper", r.global_upper}, {"passed", r.global_test_passed},
                      {"alpha", o.alpha_global}};
  j["w_critical"] = r.w_critical;
  j["outliers_remaining"] = r.outliers_remaining;
  j["covariance"] = matrix_json(r.covariance);
  j["covariance_a_posteriori"] = matrix_json(r.covariance_a_posteriori);
  j["origin"] = vec(r.origin);
  nlohmann::json residuals = nlohmann::json::array();
  for (const auto& t : r.residuals) {
    residuals.push_back({{"source_id", t.source_id}, {"target_id", t.target_id}, {"used", t.used},
                         {"v", vec(t.residual)}, {"sigma", vec(t.sigma)}, {"w", vec(t.w)},
                         {"redundancy", vec(t.redundancy)}});
  }
  j["residuals"] = residuals;
  nlohmann::json excluded = nlohmann::json::array();
  for (const auto& x : r.excluded) {
    excluded.push_back({{"source_id", x.source_id}, {"target_id", x.target_id}, {"round", x.round},
                        {"axis", x.axis}, {"w", x.w}, {"critical", x.critical}, {"reason", x.reason}});
  }
  j["excluded"] = excluded;
  if (m) {
    nlohmann::json matches = nlohmann::json::array();
    for (const auto& p : m->pairs) matches.push_back({p.source.id, p.target.id});
    j["matching_result"] = {{"candidates", m->candidates}, {"edges", m->edges}, {"matches", matches},
                            {"clique_exact", m->clique_exact}, {"valid", m->valid}, {"message", m->message}};
  }
  j["options"] = {{"estimate_scale", o.estimate_scale}, {"alpha_w", o.alpha_w}, {"alpha_global", o.alpha_global},
                  {"min_targets", o.min_targets}, {"max_excluded", o.max_excluded}};
  return j;
}

}  // namespace georeg::pipeline
