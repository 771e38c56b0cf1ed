#pragma once
// The JSON form of a pairwise registration (what `georeg register --out result.json` writes).
// Keys: T_target_source (4x4 row-major), converged, termination, message, iterations, fitness,
// inlier_rmse [m], num_inliers, final_cost, information (6x6, tangent [rotation, translation],
// right perturbation in the local frame at "origin"), covariance (6x6, [rad^2, m^2]), sigma0,
// degeneracy_ratio, degenerate, origin [m], timing_ms {stage: ms, ..., total}, and "options".

#include "registration/registration.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace georeg::pipeline {

nlohmann::json registration_json(const registration::RegistrationResult& result,
                                 const registration::RegistrationOptions& options);

/// Writes `j` pretty-printed through a temporary file (nothing is left behind on failure).
void write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace georeg::pipeline
