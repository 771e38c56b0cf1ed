// `georeg odometry` on the built binary: the poses of a KITTI-format sequence as TUM, and a bad
// scan directory as one `error:` line.

#include "cli_fixture.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using georeg::test::data_path;

// `georeg odometry` on the 6-frame 64-beam sequence: a TUM with 6 poses at 10 Hz, the first the
// identity, the last ~3.58 m ahead (data README: chain 5->0 = 3.576 m); a bad directory gives one
// `error:` line, exit 1 and no output.
TEST_F(Cli, OdometryWritesSixPosesAndRejectsABadDirectory) {
  const std::string seq = data_path("pointclouds/hdl64_kitti_format_sequence_patchworkpp/velodyne");
  const CliRun r = run("odometry --scans " + seq + " --out " + path("traj.tum") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("traj.tum"));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 8u);
    EXPECT_NEAR(rows[k][0], 0.1 * k, 1e-9);
  }
  EXPECT_NEAR(rows[0][1], 0.0, 1e-12);
  EXPECT_NEAR(rows[0][7], 1.0, 1e-12);
  EXPECT_NEAR(rows[5][1], 3.576, 0.02);
  EXPECT_NEAR(rows[5][2], 0.058, 0.02);

  fs::remove(path("traj.tum"));
  const CliRun bad = run("odometry --scans " + path("no_such_dir") + " --out " + path("bad.tum"));
  EXPECT_EQ(bad.exit_code, 1);
  expect_error(bad, {"no_such_dir", "no such scan file or folder"});
}
