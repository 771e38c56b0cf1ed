#include "trajectory/ins_output.hpp"

#include "io/atomic_file.hpp"
#include "io/text_parse.hpp"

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
  std::string text =
      "t_s,sensor,input_index,observations,kept,global_T,global_critical,global_passed,excluded,max_abs_w,"
      "w_critical,min_mdb,max_mdb,system_noise_inflated\n";
  for (const InsUpdateRecord& u : solution.updates) {
    double max_w = 0.0;
    for (double w : u.test.w) max_w = std::max(max_w, std::abs(w));
    const auto [min_mdb, max_mdb] = u.test.mdb.empty()
                                        ? std::pair<double, double>{0.0, 0.0}
                                        : std::pair<double, double>{*std::min_element(u.test.mdb.begin(), u.test.mdb.end()),
                                                                    *std::max_element(u.test.mdb.begin(), u.test.mdb.end())};
    io::append_number(text, u.t_s);
    text += ',';
    text += to_string(u.sensor);
    text += ',' + std::to_string(u.input_index) + ',' + std::to_string(u.test.num_observations) + ',' +
            std::to_string(u.test.dof) + ',';
    for (double v : {u.test.global_statistic, u.test.global_critical}) {
      io::append_number(text, v);
      text += ',';
    }
    text += (u.test.global_passed ? "1," : "0,") + std::to_string(u.test.num_excluded) + ',';
    for (double v : {max_w, u.test.w_critical, min_mdb, max_mdb}) {
      io::append_number(text, v);
      text += ',';
    }
    text += u.system_noise_inflated ? "1\n" : "0\n";
  }
  io::AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace georeg::trajectory
