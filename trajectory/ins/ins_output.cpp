#include "trajectory/ins/ins_output.hpp"

#include "trajectory/estimation/update_test_log.hpp"

#include <algorithm>
#include <cmath>

namespace georeg::trajectory {

using namespace ins;

NavigationSolution to_navigation_solution(const InsSolution& solution, TimeScale time_scale) {
  NavigationSolution out;
  out.name = "ins";
  out.time_scale = time_scale;
  out.world.kind = WorldFrame::Kind::LocalEnu;
  out.world.origin = solution.frame.origin();
  out.epochs.reserve(solution.epochs.size());
  for (const InsEpoch& e : solution.epochs) {
    const NavState& nav = e.nominal.nav;
    const Eigen::Matrix3d R_level_t = solution.frame.R_enu_t(nav.p_t);
    NavigationEpoch row;
    row.t_s = nav.t_s;
    row.position_m = nav.p_t;
    row.velocity_mps = nav.v_t;
    row.rph_rad = rph_from_R_level_body(R_level_t * nav.q_t_body.toRotationMatrix());
    row.sigma_position_m = e.P.diagonal().segment<3>(kPos).cwiseSqrt();
    row.sigma_velocity_mps = e.P.diagonal().segment<3>(kVel).cwiseSqrt();
    // Attitude error in the level frame rotated to (forward, left, up) of the heading.
    const double h = row.rph_rad.z();
    Eigen::Matrix3d R_fwd_level;
    R_fwd_level << std::sin(h), std::cos(h), 0.0, -std::cos(h), std::sin(h), 0.0, 0.0, 0.0, 1.0;
    const Eigen::Matrix3d M = R_fwd_level * R_level_t;
    const Eigen::Matrix3d P_att = M * e.P.block<3, 3>(kAtt, kAtt) * M.transpose();
    row.sigma_rph_rad = P_att.diagonal().cwiseSqrt();
    out.epochs.push_back(row);
  }
  return out;
}

void write_ins_test_log(const std::string& path, const InsSolution& solution) {
  std::vector<UpdateLogRow> rows;
  rows.reserve(solution.updates.size());
  for (const InsUpdateRecord& u : solution.updates)
    rows.push_back({u.t_s, to_string(u.sensor), u.input_index, &u.test, u.system_noise_inflated});
  write_update_test_log(path, rows);
}

}  // namespace georeg::trajectory
