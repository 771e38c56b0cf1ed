#pragma once
// The per-update statistical test log every filter writes next to its trajectory (CSV, one row
// per update): time, sensor, input index, observations, kept, global statistic and critical
// value, passed, excluded count, largest |w| and its critical value, smallest and largest MDB,
// system-noise inflation.

#include "trajectory/estimation/kalman_update.hpp"

#include <string>
#include <vector>

namespace georeg::trajectory {

struct UpdateLogRow {
  double t_s = 0.0;
  const char* sensor = "";
  std::size_t input_index = 0;
  const UpdateTest* test = nullptr;  ///< not owned
  bool system_noise_inflated = false;
};

/// Writes `rows` through an atomic file.
void write_update_test_log(const std::string& path, const std::vector<UpdateLogRow>& rows);

}  // namespace georeg::trajectory
