#pragma once
// The JSON form of a pairwise registration (what `georeg register --out result.json` writes).
// Keys: T_target_source (4x4 row-major), valid, reasons (why not, one line each), notes, converged,
// termination, message, iterations, fitness,
// inlier_rmse [m], num_inliers, final_cost, information (6x6, tangent [rotation, translation],
// right perturbation in the local frame at "origin"), covariance (6x6, [rad^2, m^2]), sigma0,
// degeneracy_ratio, degenerate, origin [m], timing_ms {stage: ms, ..., total}, and "options".
// With a coarse stage (`--coarse fpfh` or `--coarse targets`) the file also holds "coarse" (coarse_json), next to the
// fine result; when the coarse stage failed, only "coarse" and "error" are written.

#include "registration/coarse/coarse_registration.hpp"
#include "registration/fine/registration.hpp"
#include "registration/targets/target_alignment.hpp"
#include "registration/targets/target_matching.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace georeg::pipeline {

nlohmann::json registration_json(const registration::RegistrationResult& result,
                                 const registration::RegistrationOptions& options);

/// The coarse stage: method, solver, correspondences, inliers (count), inlier_ratio, valid, message,
/// iterations, clique_size / clique_exact (clique solver), time_ms, timing_ms {stage: ms},
/// T_target_source (4x4 row-major; for diagnosis only when valid is false), and its "options".
nlohmann::json coarse_json(const registration::CoarseResult& result, const registration::CoarseOptions& options);

/// The coarse stage by targets (`--coarse targets`), under "coarse" like coarse_json: method
/// "targets", matching ("id" or "geometry"), correspondences (pairs), inliers (targets used),
/// valid, message, time_ms, T_target_source, scale, sigma0, redundancy, vtpv, global_test {lower,
/// upper, passed, alpha}, w_critical, outliers_remaining, covariance and covariance_a_posteriori
/// (6x6, tangent [rotation (left, target axes), translation of the point "origin"], rad^2 / m^2),
/// origin [m], residuals [{source_id, target_id, used, v, sigma, w, redundancy}] (v, sigma [m]),
/// excluded [{source_id, target_id, round, axis, w, critical, reason}], and with geometry
/// matching "matching_result" {candidates, edges, matches, clique_exact, message}.
nlohmann::json targets_coarse_json(const registration::TargetAlignmentResult& result,
                                   const registration::TargetAlignmentOptions& options, const std::string& matching,
                                   const registration::TargetMatchingResult* matching_result, double time_ms);

}  // namespace georeg::pipeline
