#pragma once
// What the INS filter hands to files and to georeferencing: its epochs as a NavigationSolution
// (the georeg trajectory CSV rows, trajectory/poses/navigation_solution.hpp) in the LocalEnu world frame
// of its tangent frame, and the per-update statistical test log.

#include "trajectory/ins/ins_filter.hpp"
#include "trajectory/poses/navigation_solution.hpp"

#include <string>

namespace georeg::trajectory {

/// Epochs of `solution` as rows: position and velocity in the tangent frame (= LocalEnu at its
/// origin), roll/pitch/heading in the local level at each position, and 1-sigma values from the
/// covariance (attitude sigmas: the attitude-error covariance rotated into the heading-aligned
/// level frame, so roll is about the forward and pitch about the left axis).
NavigationSolution to_navigation_solution(const InsSolution& solution, TimeScale time_scale);

/// Writes the per-update test log (trajectory/estimation/update_test_log.hpp).
void write_ins_test_log(const std::string& path, const InsSolution& solution);

}  // namespace georeg::trajectory
