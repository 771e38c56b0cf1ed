#include "trajectory/estimation/update_test_log.hpp"

#include "io/atomic_file.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <cmath>

namespace georeg::trajectory {

void write_update_test_log(const std::string& path, const std::vector<UpdateLogRow>& rows) {
  std::string text =
      "t_s,sensor,input_index,observations,kept,global_T,global_critical,global_passed,excluded,max_abs_w,"
      "w_critical,min_mdb,max_mdb,system_noise_inflated\n";
  for (const UpdateLogRow& r : rows) {
    const UpdateTest& t = *r.test;
    double max_w = 0.0;
    for (double w : t.w) max_w = std::max(max_w, std::abs(w));
    const auto [min_mdb, max_mdb] = t.mdb.empty()
                                        ? std::pair<double, double>{0.0, 0.0}
                                        : std::pair<double, double>{*std::min_element(t.mdb.begin(), t.mdb.end()),
                                                                    *std::max_element(t.mdb.begin(), t.mdb.end())};
    io::append_number(text, r.t_s);
    text += ',';
    text += r.sensor;
    text += ',' + std::to_string(r.input_index) + ',' + std::to_string(t.num_observations) + ',' +
            std::to_string(t.dof) + ',';
    for (double v : {t.global_statistic, t.global_critical}) {
      io::append_number(text, v);
      text += ',';
    }
    text += (t.global_passed ? "1," : "0,") + std::to_string(t.num_excluded) + ',';
    for (double v : {max_w, t.w_critical, min_mdb, max_mdb}) {
      io::append_number(text, v);
      text += ',';
    }
    text += r.system_noise_inflated ? "1\n" : "0\n";
  }
  io::AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace georeg::trajectory
