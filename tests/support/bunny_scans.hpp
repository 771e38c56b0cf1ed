#pragma once
// The Stanford bunny range scans with their bun.conf poses ($GEOREG_DATA/pointclouds/
// stanford_bunny_scans, see its README), and the pairs of them that overlap.

#include "io/point_cloud_io.hpp"
#include "registration/search/kdtree.hpp"
#include "support/data.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace georeg::test {

struct BunnyScan {
  std::string name;
  io::PointCloud cloud;
  Eigen::Isometry3d T_world_scan;
};

/// bun.conf lines `bmesh <file> tx ty tz qx qy qz qw`. The data folder's README found (by testing
/// every convention) that p_world = R(q)^T p_scan + t is the one that makes the scans overlap,
/// R(q) the Hamilton rotation matrix of the unit quaternion.
inline std::vector<BunnyScan> load_bunny() {
  const std::string dir = data_path("pointclouds/stanford_bunny_scans/");
  std::ifstream conf(dir + "bun.conf");
  if (!conf) throw std::runtime_error("cannot open " + dir + "bun.conf");
  std::vector<BunnyScan> scans;
  std::string line;
  while (std::getline(conf, line)) {
    std::istringstream in(line);
    std::string tag, file;
    double tx, ty, tz, qx, qy, qz, qw;
    if (!(in >> tag) || tag != "bmesh") continue;
    if (!(in >> file >> tx >> ty >> tz >> qx >> qy >> qz >> qw)) throw std::runtime_error("bad bun.conf line: " + line);
    BunnyScan s;
    s.name = file.substr(0, file.rfind('.'));
    s.cloud = io::read_point_cloud(dir + file);
    s.T_world_scan = Eigen::Isometry3d::Identity();
    s.T_world_scan.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix().transpose();
    s.T_world_scan.translation() = Eigen::Vector3d(tx, ty, tz);
    scans.push_back(std::move(s));
  }
  return scans;
}

/// Fraction of `a`'s points that, moved by T_b_a, have a point of `b_tree` within `radius`.
inline double covered_fraction(const io::PointCloud& a, const Eigen::Isometry3d& T_b_a,
                               const registration::KdTree& b_tree, double radius) {
  std::size_t hit = 0;
  std::uint32_t idx;
  double sq;
  for (const Eigen::Vector3d& p : a.points) hit += b_tree.nearest(T_b_a * p, idx, sq, radius * radius);
  return a.points.empty() ? 0.0 : static_cast<double>(hit) / a.points.size();
}

struct BunnyPair {
  std::size_t source, target;  ///< indices into the scans
  double overlap;
};

/// Every pair of scans each of which shares at least `min_overlap` of its points with the other
/// (within 1 mm: the data README's fitness radius, about twice the point spacing plus the scans'
/// 0.3 mm RMSE) under bun.conf.
inline std::vector<BunnyPair> overlapping_pairs(const std::vector<BunnyScan>& scans, double min_overlap) {
  std::vector<registration::KdTree> trees;
  trees.reserve(scans.size());
  for (const BunnyScan& s : scans) trees.emplace_back(s.cloud.points);
  std::vector<BunnyPair> pairs;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    for (std::size_t j = i + 1; j < scans.size(); ++j) {
      const Eigen::Isometry3d T_j_i = scans[j].T_world_scan.inverse() * scans[i].T_world_scan;
      const double ov = std::min(covered_fraction(scans[i].cloud, T_j_i, trees[j], 0.001),
                                 covered_fraction(scans[j].cloud, T_j_i.inverse(), trees[i], 0.001));
      if (ov >= min_overlap) pairs.push_back({i, j, ov});
    }
  }
  return pairs;
}

}  // namespace georeg::test
