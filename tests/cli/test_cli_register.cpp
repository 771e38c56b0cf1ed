// `georeg register` on the built binary: the good path checks the numbers written to result.json
// (fine registration, and the coarse stage from surveyed targets); each bad input checks the
// `error:` line, the exit code and that nothing was written.

#include "cli_fixture.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "support/data.hpp"
#include "support/pose_error.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using georeg::test::data_path;
using georeg::test::repo_test_path;

namespace {

const std::string kHdl = "pointclouds/hdl32_lidar_pair_koide/small_gicp/";

Eigen::Isometry3d matrix_from_json(const nlohmann::json& j) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = j[r][c].get<double>();
  return Eigen::Isometry3d(M);
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return georeg::test::pose_error(a, b).rotation_deg;
}

}  // namespace

TEST_F(Cli, RegisterGicpWritesResultAndAlignedCloud) {
  const std::string src = data_path(kHdl + "source.ply"), tgt = data_path(kHdl + "target.ply");
  const CliRun r = run("register --source " + src + " --target " + tgt + " --method gicp --out " + path("result.json") +
                    " --aligned " + path("aligned.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("converged"), std::string::npos);

  std::ifstream in(path("result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"T_target_source", "converged", "iterations", "fitness", "inlier_rmse", "num_inliers",
                          "information", "covariance", "degenerate", "timing_ms", "termination"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const Eigen::Isometry3d T = matrix_from_json(j["T_target_source"]);
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(data_path(kHdl + "T_target_source.txt"));
  EXPECT_LT(rotation_error_deg(T, ref), 1.0);
  EXPECT_LT((ref.inverse() * T).translation().norm(), 0.05);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_FALSE(j["degenerate"].get<bool>());
  EXPECT_GT(j["fitness"].get<double>(), 0.9);
  EXPECT_GT(j["num_inliers"].get<int>(), 5000);
  EXPECT_EQ(j["information"].size(), 6u);
  EXPECT_EQ(j["information"][0].size(), 6u);
  EXPECT_GT(j["information"][3][3].get<double>(), 0.0);
  for (const char* stage : {"downsample", "preprocess", "optimize", "evaluate", "total"}) {
    EXPECT_TRUE(j["timing_ms"].contains(stage)) << stage;
  }

  // The aligned cloud is the full-resolution source moved by T.
  const auto source = georeg::io::read_point_cloud(src);
  const auto aligned = georeg::io::read_point_cloud(path("aligned.ply"));
  ASSERT_EQ(aligned.size(), source.size());
  for (std::size_t i = 0; i < source.size(); i += 997) {
    EXPECT_LT((aligned.points[i] - T * source.points[i]).norm(), 1e-4);
  }
  EXPECT_TRUE(aligned.has_intensity());
}

TEST_F(Cli, RegisterNdtFromInitMatrixAndThreadsAgree) {
  const std::string src = data_path(kHdl + "source.ply"), tgt = data_path(kHdl + "target.ply");
  const std::string init = data_path(kHdl + "T_target_source.txt");
  for (int threads : {1, 2}) {
    const std::string out = path("ndt" + std::to_string(threads) + ".json");
    const CliRun r = run("register --source " + src + " --target " + tgt + " --method ndt --init " + init +
                      " --threads " + std::to_string(threads) + " --quiet --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  std::ifstream a(path("ndt1.json")), b(path("ndt2.json"));
  const nlohmann::json ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
  EXPECT_EQ(ja["T_target_source"], jb["T_target_source"]);
  EXPECT_EQ(ja["options"]["method"], "ndt");
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(init);
  EXPECT_LT(rotation_error_deg(matrix_from_json(ja["T_target_source"]), ref), 1.0);
}

TEST_F(Cli, RegisterMissingSourceFileFailsNamingTheFile) {
  const CliRun r = run("register --source " + path("nope.ply") + " --target " + data_path(kHdl + "target.ply") +
                    " --out " + path("result.json"));
  expect_error(r, {"nope.ply", "cannot"});
}

TEST_F(Cli, RegisterCorruptSourceFileFailsNamingTheFile) {
  const CliRun r = run("register --source " + repo_test_path("io/truncated.ply") + " --target " +
                    data_path(kHdl + "target.ply") + " --out " + path("result.json"));
  expect_error(r, {"truncated.ply"});
}

TEST_F(Cli, RegisterEmptyTargetFileFailsNamingTheFile) {
  const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                    repo_test_path("io/empty.pcd") + " --out " + path("result.json"));
  expect_error(r, {"empty.pcd"});
}

TEST_F(Cli, RegisterCloudWithoutFinitePointsFailsSayingSo) {
  const CliRun r = run("register --source " + repo_test_path("cli/all_nan.xyz") + " --target " +
                    data_path(kHdl + "target.ply") + " --out " + path("result.json"));
  expect_error(r, {"all_nan.xyz", "no finite points"});
}

TEST_F(Cli, RegisterUnknownMethodFailsNamingOptionAndValue) {
  const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                    data_path(kHdl + "target.ply") + " --method sicp --out " + path("result.json"));
  expect_error(r, {"--method", "sicp"});
}

TEST_F(Cli, RegisterBadInitMatricesFailNamingTheFileAndTheFault) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cli/matrix_15_numbers.txt", "expected 16 numbers"},
      {"cli/matrix_not_rigid.txt", "orthonormal rotation"},
      {"cli/matrix_bad_token.txt", "expected a finite number"},
      {"cli/does_not_exist.txt", "cannot open"}};
  for (const auto& [file, phrase] : cases) {
    const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                      data_path(kHdl + "target.ply") + " --init " + repo_test_path(file) + " --out " +
                      path("result.json"));
    expect_error(r, {fs::path(file).filename().string(), phrase});
  }
}

TEST_F(Cli, RegisterBadOptionValueOrMissingRequiredOptionFailsNamingIt) {
  CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " + data_path(kHdl + "target.ply") +
              " --max-corr -1 --out " + path("result.json"));
  expect_error(r, {"--max-corr", "must be > 0"});  // the flag the user typed, not the field behind it
  EXPECT_EQ(r.exit_code, 2);
  r = run("register --source " + data_path(kHdl + "source.ply") + " --out " + path("result.json"));
  expect_error(r, {"--target"});
  r = run("register --source " + data_path(kHdl + "source.ply") + " --target " + data_path(kHdl + "target.ply") +
          " --threads two --out " + path("result.json"));
  expect_error(r, {"--threads"});
}

TEST_F(Cli, UnwritableOutputLeavesNothing) {
  const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                    data_path(kHdl + "target.ply") + " --aligned " + path("aligned.ply") + " --out " +
                    path("missing_dir/result.json"));
  expect_error(r, {"missing_dir/result.json"});
}

// --- register --coarse targets ---------------------------------------------------------------

namespace {

/// Five target centres in the HDL-32E target scan's frame; the source file holds them mapped by the
/// reference transform, with a fixed +-0.5 mm error pattern; `wrong_id` is put 0.4 m off in the
/// target file (a mistaken target); `id_offset` renames the source ids.
void write_hdl_targets(const std::string& src_csv, const std::string& tgt_csv, int wrong_id, int id_offset) {
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(data_path(kHdl + "T_target_source.txt"));
  const std::vector<Eigen::Vector3d> in_target = {
      {4.0, 1.0, 0.2}, {-2.0, 5.0, 0.5}, {-5.0, -3.0, 0.1}, {3.0, -6.0, 0.8}, {1.0, 2.0, 1.5}};
  std::ofstream s(src_csv), t(tgt_csv);
  s.precision(10);
  t.precision(10);
  s << "id,x,y,z,sigma_x,sigma_y,sigma_z\n";
  t << "# target scan, sigmas from --target-sigma\n";
  for (std::size_t i = 0; i < in_target.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const double e = (i % 2 ? 0.0005 : -0.0005);
    const Eigen::Vector3d a = ref.inverse() * in_target[i] + Eigen::Vector3d(e, -e, e);
    const Eigen::Vector3d b = in_target[i] + (id == wrong_id ? Eigen::Vector3d(0.4, 0.0, 0.0) : Eigen::Vector3d(-e, 0.0, e));
    s << id + id_offset << ',' << a.x() << ',' << a.y() << ',' << a.z() << ",0.001,0.001,0.001\n";
    t << id << ',' << b.x() << ',' << b.y() << ',' << b.z() << '\n';
  }
}

}  // namespace

TEST_F(Cli, RegisterCoarseTargetsExcludesTheWrongTargetThenRunsTheFineStage) {
  const std::string src = data_path(kHdl + "source.ply"), tgt = data_path(kHdl + "target.ply");
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(data_path(kHdl + "T_target_source.txt"));
  write_hdl_targets(path("s.csv"), path("t.csv"), 5, 0);
  const CliRun r = run("register --source " + src + " --target " + tgt + " --coarse targets --source-targets " +
                       path("s.csv") + " --target-targets " + path("t.csv") + " --out " + path("result.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("excluded target 5"), std::string::npos) << r.out;
  std::ifstream in(path("result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& c = j["coarse"];
  EXPECT_EQ(c["method"], "targets");
  EXPECT_EQ(c["matching"], "id");
  EXPECT_TRUE(c["valid"].get<bool>());
  EXPECT_EQ(c["correspondences"].get<int>(), 5);
  EXPECT_EQ(c["inliers"].get<int>(), 4);
  ASSERT_EQ(c["excluded"].size(), 1u);
  EXPECT_EQ(c["excluded"][0]["target_id"].get<int>(), 5);
  EXPECT_GT(std::abs(c["excluded"][0]["w"].get<double>()), c["w_critical"].get<double>());
  EXPECT_EQ(c["residuals"].size(), 5u);
  EXPECT_FALSE(c["residuals"][4]["used"].get<bool>());
  EXPECT_NEAR(c["residuals"][4]["v"][0].get<double>(), -0.4, 0.01);  // the 0.4 m it was put off by
  EXPECT_EQ(c["covariance"].size(), 6u);
  EXPECT_GT(c["covariance"][2][2].get<double>(), 0.0);
  EXPECT_EQ(c["redundancy"].get<int>(), 6);
  EXPECT_GT(c["sigma0"].get<double>(), 0.0);
  EXPECT_LT(c["sigma0"].get<double>(), 2.0);
  const Eigen::Isometry3d Tc = matrix_from_json(c["T_target_source"]);
  EXPECT_LT(rotation_error_deg(Tc, ref), 0.02);
  EXPECT_LT((ref.inverse() * Tc).translation().norm(), 0.003);
  // The fine stage ran from it.
  const Eigen::Isometry3d T = matrix_from_json(j["T_target_source"]);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LT(rotation_error_deg(T, ref), 1.0);
  EXPECT_LT((ref.inverse() * T).translation().norm(), 0.05);

  // Without ids: the same targets matched by their distances (source ids renamed 101..105); the
  // wrong target fits no distance and is left out of the match.
  write_hdl_targets(path("s2.csv"), path("t2.csv"), 5, 100);
  const CliRun g = run("register --source " + src + " --target " + tgt + " --coarse targets --target-matching geometry" +
                       " --source-targets " + path("s2.csv") + " --target-targets " + path("t2.csv") + " --quiet --out " +
                       path("geometry.json"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  std::ifstream gin(path("geometry.json"));
  const nlohmann::json gj = nlohmann::json::parse(gin);
  EXPECT_EQ(gj["coarse"]["matching"], "geometry");
  ASSERT_EQ(gj["coarse"]["matching_result"]["matches"].size(), 4u);
  for (const auto& m : gj["coarse"]["matching_result"]["matches"]) EXPECT_EQ(m[0].get<int>(), m[1].get<int>() + 100);
  EXPECT_LT(rotation_error_deg(matrix_from_json(gj["coarse"]["T_target_source"]), ref), 0.02);
}

TEST_F(Cli, RegisterCoarseTargetsBadInputFailsWithTheReason) {
  const std::string clouds = "register --source " + data_path(kHdl + "source.ply") + " --target " +
                             data_path(kHdl + "target.ply") + " --out " + path("result.json");
  {
    std::ofstream(path("bad.csv")) << "id,x,y,z\n1,0,0,0\n2,1,x,0\n";
    std::ofstream(path("ok.csv")) << "1,0,0,0\n2,1,0,0\n3,0,1,0\n";
  }
  CliRun r = run(clouds + " --coarse targets --source-targets " + path("ok.csv") + " --target-targets " + path("bad.csv"));
  std::filesystem::remove(path("bad.csv"));
  std::filesystem::remove(path("ok.csv"));
  expect_error(r, {"bad.csv", "line 3", "y 'x'", "finite number"});

  r = run(clouds + " --coarse targets --source-targets " + path("s.csv"));
  expect_error(r, {"--coarse targets needs --source-targets and --target-targets"});
  r = run(clouds + " --source-targets " + path("s.csv"));
  expect_error(r, {"need --coarse targets"});
  r = run(clouds + " --coarse targets --source-targets a.csv --target-targets b.csv --target-matching name");
  expect_error(r, {"--target-matching", "expected id or geometry"});
  r = run(clouds + " --coarse targets --source-targets " + path("missing.csv") + " --target-targets b.csv");
  expect_error(r, {"missing.csv"});

  // Two common ids only: the coarse stage fails (exit 3), result.json says why, nothing else written.
  {
    std::ofstream(path("s.csv")) << "1,0,0,0\n2,5,0,0\n3,0,5,0\n";
    std::ofstream(path("t.csv")) << "1,0,0,0\n2,5,0,0\n4,0,5,0\n";
  }
  r = run(clouds + " --coarse targets --source-targets " + path("s.csv") + " --target-targets " + path("t.csv") +
          " --aligned " + path("aligned.ply"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err.rfind("error: coarse registration failed: 2 target pairs, at least 3 needed", 0), 0u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("aligned.ply")));
  std::ifstream in(path("result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["coarse"]["valid"].get<bool>());
  EXPECT_FALSE(j.contains("T_target_source"));
}
