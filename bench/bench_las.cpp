// georeg_bench_las: memory and speed of LAS writing and georeferencing, measured.
//
//   (1) LAS: stream-write N points (default 1e8; LAS 1.4, point format 6, UTM zone 32N coordinates
//       at 0.1 mm scale, GPS time, intensity, two returns, classes, scan angle, point source id =
//       frame) to a temporary file chunk by chunk, then stream-read it back and check a checksum of
//       every record. Write and read each run in a forked child, so the peak resident memory
//       (wait4's ru_maxrss) is that phase's alone. Must hold: peak <= 1 GB, read >= 50 M points/s.
//   (2) Georeferencing on in-memory HDL-64-like sweeps (10 Hz, 64 beams, per-point time) with a
//       200 Hz trajectory in UTM zone 32N: Georeferencer::georeference on 1 and 2 threads, and the
//       streaming georeference_to_las end to end. Must hold: >= 20 M points/s per thread.
//   (3) Reference: the first M points (default 1e7) written by PCL as binary PCD (PointXYZI, x y z
//       as float relative to the LAS offset), read by pcl::io::loadPCDFile<PointXYZI>, by georeg's
//       io::read_pcd, and the same M points read from the LAS file, all from a warm page cache.
//
// Times exclude generating the synthetic records and computing checksums; they include every
// byte's trip through the kernel (pwrite / pread on a page-cached file). Temporary files go to
// $TMPDIR (default /tmp) and are removed at the end; the free space is checked first and N
// reduced with a message if the disk is short.
//
// Usage: georeg_bench_las [--points N] [--georef-points N] [--pcd-points N] [--chunk N]
//                         [--runs N] [--tmpdir DIR]      (counts accept 1e7 notation)

#include "io/las.hpp"
#include "core/constants.hpp"
#include "io/pcd.hpp"
#include "io/point_cloud.hpp"
#include "pipeline/georeferencing/georeference.hpp"
#include "trajectory/poses/pose_trajectory.hpp"

#ifndef GEOREG_BENCH_HAVE_PCL
#define GEOREG_BENCH_HAVE_PCL 0
#endif
#if GEOREG_BENCH_HAVE_PCL
#include "bench/median.hpp"
#include "bench/peer_pcd.hpp"
#endif

#include <Eigen/Geometry>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using georeg::io::LasPoint;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using georeg::bench::median;

struct Args {
  std::uint64_t points = 100'000'000;
  std::uint64_t georef_points = 10'000'000;
  std::uint64_t pcd_points = 10'000'000;
  std::size_t chunk = 1 << 16;
  int runs = 3;
  std::string tmpdir;
};

std::uint64_t parse_count(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v >= 1.0) || v > 1e12) {
    throw std::invalid_argument(flag + " = '" + text + "': expected a count >= 1 (e.g. 1e7)");
  }
  return static_cast<std::uint64_t>(std::llround(v));
}

Args parse_args(int argc, char** argv) {
  Args a;
  const char* env = std::getenv("TMPDIR");
  a.tmpdir = env && *env ? env : "/tmp";
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--help" || f == "-h") {
      std::printf("usage: %s [--points N] [--georef-points N] [--pcd-points N] [--chunk N] [--runs N] [--tmpdir DIR]\n", argv[0]);
      std::exit(0);
    }
    if (i + 1 >= argc) throw std::invalid_argument(f + ": missing value");
    const char* v = argv[++i];
    if (f == "--points") a.points = parse_count(f, v);
    else if (f == "--georef-points") a.georef_points = parse_count(f, v);
    else if (f == "--pcd-points") a.pcd_points = parse_count(f, v);
    else if (f == "--chunk") a.chunk = static_cast<std::size_t>(parse_count(f, v));
    else if (f == "--runs") a.runs = static_cast<int>(parse_count(f, v));
    else if (f == "--tmpdir") a.tmpdir = v;
    else throw std::invalid_argument("unknown flag " + f);
  }
  return a;
}

// ---- synthetic records --------------------------------------------------------------------------

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr double kScale = 1e-4;                      // [m] 0.1 mm, georeg's default resolution
constexpr double kOffset[3] = {500000.0, 5400000.0, 0.0};  // UTM 32N, round values below the data
constexpr double kPointRate = 1e6;                   // [points/s] of the simulated scanner
constexpr double kGpsTime0 = 172800.0;               // [s] GPS time of week (Tuesday 00:00)
constexpr std::uint64_t kPointsPerFrame = 100'000;   // point source id = frame

// Record i of a 10 m/s drive: a 100 m wide corridor along easting, heights 250–280 m.
LasPoint make_record(std::uint64_t i) {
  const std::uint64_t r = splitmix64(i);
  const double t = static_cast<double>(i) / kPointRate;
  LasPoint p;
  const double e = 10.0 * t + static_cast<double>(r & 0xFFFFF) * (100.0 / 1048576.0) - 50.0;
  const double n = 200.0 + static_cast<double>((r >> 20) & 0xFFFFF) * (100.0 / 1048576.0);
  const double h = 250.0 + static_cast<double>((r >> 40) & 0xFFF) * (30.0 / 4096.0);
  p.x = static_cast<std::int32_t>(std::llround(e / kScale));  // offset already subtracted
  p.y = static_cast<std::int32_t>(std::llround(n / kScale));
  p.z = static_cast<std::int32_t>(std::llround(h / kScale));
  p.intensity = static_cast<std::uint16_t>(r >> 48);
  p.number_of_returns = 2;
  p.return_number = 1 + static_cast<std::uint8_t>((r >> 52) & 1);
  p.classification = ((r >> 53) & 1) ? 2 : 6;
  p.scan_angle = static_cast<std::int16_t>(static_cast<int>((r >> 54) % 10001) - 5000);  // ±30° in 0.006°
  p.point_source_id = static_cast<std::uint16_t>(i / kPointsPerFrame);
  p.gps_time = kGpsTime0 + t;
  return p;
}

// Order-sensitive digest of the fields a format-6 record holds.
std::uint64_t record_digest(const LasPoint& p, std::uint64_t i) {
  std::uint64_t g;
  std::memcpy(&g, &p.gps_time, 8);
  std::uint64_t h = static_cast<std::uint32_t>(p.x) | static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.y)) << 32;
  h = splitmix64(h ^ i) ^ (static_cast<std::uint32_t>(p.z) | static_cast<std::uint64_t>(p.intensity) << 32 |
                          static_cast<std::uint64_t>(p.return_number) << 48 | static_cast<std::uint64_t>(p.number_of_returns) << 52 |
                          static_cast<std::uint64_t>(p.classification) << 56);
  h = splitmix64(h) ^ g;
  h = splitmix64(h) ^ (static_cast<std::uint16_t>(p.scan_angle) | static_cast<std::uint64_t>(p.point_source_id) << 16 |
                       static_cast<std::uint64_t>(p.user_data) << 32 | static_cast<std::uint64_t>(p.classification_flags) << 40);
  return splitmix64(h);
}

// ---- one phase in a child process ---------------------------------------------------------------

struct PhaseResult {
  std::uint64_t points = 0;
  double io_s = 0.0;      ///< inside the library calls timed
  double extra_s = 0.0;   ///< a second timed stage (read: conversion to PointCloud chunks)
  double wall_s = 0.0;    ///< the whole child, generation and checksums included
  std::uint64_t checksum = 0;
  std::uint64_t file_bytes = 0;
  long maxrss_kb = 0;     ///< filled by the parent from wait4
  char error[512] = {};
};

PhaseResult run_in_child(const std::function<PhaseResult()>& phase) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    PhaseResult r;
    try {
      r = phase();
    } catch (const std::exception& e) {
      std::snprintf(r.error, sizeof r.error, "%s", e.what());
    }
    const char* p = reinterpret_cast<const char*>(&r);
    std::size_t left = sizeof r;
    while (left > 0) {
      const ssize_t w = ::write(fds[1], p, left);
      if (w <= 0) break;
      p += w, left -= static_cast<std::size_t>(w);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  PhaseResult r;
  char* p = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof r) {
    const ssize_t n = ::read(fds[0], p + got, sizeof r - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fds[0]);
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  if (got != sizeof r) throw std::runtime_error("child process died (status " + std::to_string(status) + ")");
  if (r.error[0]) throw std::runtime_error(r.error);
  r.maxrss_kb = ru.ru_maxrss;
  return r;
}

georeg::io::LasHeader make_header() {
  georeg::io::LasHeader h;
  h.version_minor = 4;
  h.point_format = 6;
  h.point_record_length = 30;
  h.system_identifier = "georeg bench";
  h.generating_software = "georeg_bench_las";
  h.scale = {kScale, kScale, kScale};
  h.offset = {kOffset[0], kOffset[1], kOffset[2]};
  georeg::trajectory::WorldFrame world;
  world.kind = georeg::trajectory::WorldFrame::Kind::Utm;
  world.zone = {32, true};
  h.global_encoding |= georeg::io::kLasWkt;
  h.vlrs.push_back(georeg::io::make_las_wkt_vlr(georeg::pipeline::world_frame_wkt(world)));
  return h;
}

PhaseResult las_write_phase(const std::string& path, std::uint64_t count, std::size_t chunk) {
  const auto t_wall = Clock::now();
  PhaseResult r;
  georeg::io::LasWriter writer(path, make_header());
  georeg::io::LasPoints points;
  points.records.reserve(chunk);
  std::uint64_t sum = 0;
  double io_s = 0.0;
  for (std::uint64_t i0 = 0; i0 < count; i0 += chunk) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(chunk, count - i0));
    points.records.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      points.records[k] = make_record(i0 + k);
      sum += record_digest(points.records[k], i0 + k);
    }
    const auto t0 = Clock::now();
    writer.write(points);
    io_s += since(t0);
  }
  const auto t0 = Clock::now();
  writer.close();
  io_s += since(t0);
  r.points = count;
  r.io_s = io_s;
  r.checksum = sum;
  r.file_bytes = writer.header().point_data_offset + count * writer.header().point_record_length;
  r.wall_s = since(t_wall);
  return r;
}

PhaseResult las_read_phase(const std::string& path, std::size_t chunk, bool convert) {
  const auto t_wall = Clock::now();
  PhaseResult r;
  auto t0 = Clock::now();
  georeg::io::LasReader reader(path);
  double io_s = since(t0), convert_s = 0.0;
  georeg::io::LasPoints points;
  georeg::io::PointCloud cloud;
  std::uint64_t sum = 0, i = 0;
  for (;;) {
    t0 = Clock::now();
    const std::size_t n = reader.read_chunk(chunk, points);
    io_s += since(t0);
    if (n == 0) break;
    if (convert) {
      t0 = Clock::now();
      cloud.points.clear(), cloud.intensity.clear(), cloud.time.clear();
      georeg::io::append_las_points(reader.header(), points.records, 0, cloud);
      convert_s += since(t0);
    }
    for (std::size_t k = 0; k < n; ++k, ++i) sum += record_digest(points.records[k], i);
  }
  r.points = i;
  r.io_s = io_s;
  r.extra_s = convert_s;
  r.checksum = sum;
  r.wall_s = since(t_wall);
  return r;
}

// ---- georeferencing input -----------------------------------------------------------------------

// 200 Hz trajectory of a 10 m/s drive in UTM 32N with a gentle S-curve and small roll/pitch.
georeg::trajectory::PoseTrajectory make_trajectory(double t0, double t1) {
  georeg::trajectory::PoseTrajectory traj;
  traj.name = "bench 200 Hz";
  traj.world.kind = georeg::trajectory::WorldFrame::Kind::Utm;
  traj.world.zone = {32, true};
  const int n = static_cast<int>(std::ceil((t1 - t0) * 200.0)) + 3;
  for (int k = 0; k < n; ++k) {
    const double t = t0 - 0.005 + k / 200.0, s = t - t0;
    const double yaw = 0.05 * std::sin(0.2 * s), roll = 0.01 * std::sin(2 * kPi * 1.3 * s),
                 pitch = 0.005 * std::sin(2 * kPi * 0.7 * s);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
    T.translation() = Eigen::Vector3d(kOffset[0] + 10.0 * s, kOffset[1] + 250.0 + 25.0 * (1.0 - std::cos(0.2 * s)), 250.0);
    traj.t_s.push_back(t);
    traj.T_world_body.push_back(T);
  }
  return traj;
}

// HDL-64-like sweeps: 10 Hz, 64 beams from -24.9° to +2°, 2083 columns (0.173°), per-point time.
std::vector<georeg::io::PointCloud> make_sweeps(std::uint64_t total, double t0) {
  constexpr int kBeams = 64, kColumns = 2083;
  constexpr double kSweep = 0.1;
  std::vector<georeg::io::PointCloud> sweeps;
  std::uint64_t made = 0;
  for (int f = 0; made < total; ++f) {
    georeg::io::PointCloud c;
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kBeams * kColumns, total - made));
    c.points.resize(n), c.time.resize(n), c.intensity.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const int col = static_cast<int>(k / kBeams), beam = static_cast<int>(k % kBeams);
      const double az = -2 * kPi * col / kColumns;  // clockwise spin
      const double el = (-24.9 + 26.9 * beam / (kBeams - 1)) * kPi / 180.0;
      const std::uint64_t r = splitmix64(made + k);
      double range = el < -0.03 ? std::min(1.9 / std::sin(-el), 80.0) : 12.0 + 6.0 * std::sin(3.0 * az);
      range += static_cast<double>(r & 0xFFFF) * (0.02 / 65536.0);
      c.points[k] = Eigen::Vector3d(range * std::cos(el) * std::cos(az), range * std::cos(el) * std::sin(az), range * std::sin(el));
      c.time[k] = t0 + f * kSweep + kSweep * col / kColumns;
      c.intensity[k] = static_cast<float>((r >> 16) & 0xFF);
    }
    made += n;
    sweeps.push_back(std::move(c));
  }
  return sweeps;
}

Eigen::Isometry3d make_T_body_scanner() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.005, Eigen::Vector3d::UnitY())).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.5, 0.0, 1.8);
  return T;
}

struct GeorefRun {
  int threads = 1;
  double wall_s = 0.0;  ///< median over runs
  std::uint64_t points_in = 0, points_out = 0;
  double checksum = 0.0;  ///< sum over frames (in frame order) of the per-frame coordinate sums
};

GeorefRun georeference_threads(const georeg::pipeline::Georeferencer& g, const std::vector<georeg::io::PointCloud>& sweeps,
                               int threads, int runs) {
  GeorefRun out;
  out.threads = threads;
  std::vector<double> times;
  std::vector<double> frame_sum(sweeps.size());
  std::vector<std::uint64_t> frame_out(sweeps.size());
  for (int run = 0; run < runs + 1; ++run) {  // one warm-up run
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
      georeg::pipeline::GeoreferencedFrame frame;
      for (std::size_t f; (f = next.fetch_add(1)) < sweeps.size();) {
        g.georeference(sweeps[f], nullptr, frame);
        double s = 0.0;
        for (const Eigen::Vector3d& p : frame.world) s += (p.x() - kOffset[0]) + (p.y() - kOffset[1]) + p.z();
        frame_sum[f] = s;
        frame_out[f] = frame.world.size();
      }
    };
    const auto t0 = Clock::now();
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    if (run > 0) times.push_back(since(t0));
  }
  out.wall_s = median(times);
  for (std::size_t f = 0; f < sweeps.size(); ++f) {
    out.points_in += sweeps[f].size();
    out.points_out += frame_out[f];
    out.checksum += frame_sum[f];
  }
  return out;
}

// ---- table --------------------------------------------------------------------------------------

struct Row {
  std::string what;
  std::uint64_t points = 0;
  double seconds = 0.0;
  long rss_mb = -1;
  std::string must;
  double mpts() const { return seconds > 0 ? points / seconds / 1e6 : 0.0; }
};

std::string count_str(std::uint64_t n) {
  char b[32];
  if (n >= 1000000 && n % 1000000 == 0) std::snprintf(b, sizeof b, "%.0fe6", n / 1e6);
  else std::snprintf(b, sizeof b, "%llu", static_cast<unsigned long long>(n));
  return b;
}

std::uint64_t free_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) throw std::runtime_error("cannot stat " + dir + ": " + std::strerror(errno));
  return static_cast<std::uint64_t>(s.f_bavail) * s.f_frsize;
}

struct TempFiles {
  std::vector<std::string> paths;
  ~TempFiles() {
    for (const std::string& p : paths) std::remove(p.c_str());
  }
};

int run(const Args& args) {
  TempFiles temps;
  const std::string stem = args.tmpdir + "/georeg_bench_las_" + std::to_string(::getpid());
  const std::string las_path = stem + ".las", pcd_path = stem + ".pcd", geo_path = stem + "_georef.las";
  temps.paths = {las_path, pcd_path, geo_path};

  // Disk: the N-point LAS, the PCD and the georeferenced LAS, plus 10 % and 1 GB of headroom.
  std::uint64_t n = args.points;
  const std::uint64_t others = std::min(args.pcd_points, n) * 16 + args.georef_points * 30;
  const std::uint64_t avail = free_bytes(args.tmpdir);
  const auto need = [&](std::uint64_t points) { return (points * 30 + others) * 11 / 10 + (1ULL << 30); };
  std::printf("georeg_bench_las: %s has %.1f GB free; %s points need %.1f GB\n", args.tmpdir.c_str(), avail / 1e9,
              count_str(n).c_str(), need(n) / 1e9);
  if (need(n) > avail) {
    const std::uint64_t fit = avail > need(0) ? (avail - need(0)) * 10 / 11 / 30 : 0;
    n = fit / 1000000 * 1000000;
    if (n == 0) throw std::runtime_error("not enough free disk in " + args.tmpdir + " for even 1e6 points");
    std::printf("georeg_bench_las: NOT ENOUGH DISK for %s points: running %s points instead\n",
                count_str(args.points).c_str(), count_str(n).c_str());
  }
  const std::uint64_t m = std::min(args.pcd_points, n);
  std::vector<Row> rows;

  // (1) LAS streaming write and read, each in its own child process.
  std::printf("LAS write: %s points, chunks of %zu ...\n", count_str(n).c_str(), args.chunk);
  const PhaseResult w = run_in_child([&] { return las_write_phase(las_path, n, args.chunk); });
  // Flush the dirty pages first, so the kernel's writeback does not run during the timed read.
  double sync_s = 0.0;
  {
    const auto t0 = Clock::now();
    const int fd = ::open(las_path.c_str(), O_RDONLY);
    if (fd < 0 || ::fdatasync(fd) != 0) throw std::runtime_error("cannot fdatasync " + las_path);
    ::close(fd);
    sync_s = since(t0);
  }
  std::printf("LAS read ...\n");
  const PhaseResult rd = run_in_child([&] { return las_read_phase(las_path, args.chunk, false); });
  const PhaseResult rc = run_in_child([&] { return las_read_phase(las_path, args.chunk, true); });
  if (rd.points != n || rd.checksum != w.checksum || rc.checksum != w.checksum) {
    throw std::runtime_error("LAS read-back mismatch: " + std::to_string(rd.points) + " points, checksum " +
                             std::to_string(rd.checksum) + " vs written " + std::to_string(w.checksum));
  }
  const auto rss_mb = [](long kb) { return (kb + 1023) / 1024; };
  const auto gb_ok = [](long kb) { return std::string(kb <= 1024L * 1024L ? "RSS <= 1 GB: yes" : "RSS <= 1 GB: NO"); };
  rows.push_back({"LAS write, LasWriter::write+close", n, w.io_s, rss_mb(w.maxrss_kb), gb_ok(w.maxrss_kb)});
  rows.push_back({"LAS read, LasReader::read_chunk", n, rd.io_s, rss_mb(rd.maxrss_kb),
                  gb_ok(rd.maxrss_kb) + std::string(n / rd.io_s >= 50e6 ? ", >= 50 M/s: yes" : ", >= 50 M/s: NO")});
  rows.push_back({"LAS read + append_las_points (xyz double, I, t)", n, rc.io_s + rc.extra_s, rss_mb(rc.maxrss_kb), gb_ok(rc.maxrss_kb)});

  // (3) The reference: first m points as PCD, and the same m points from the LAS file.
  std::vector<double> las_m_s;
  for (int run = 0; run < args.runs + 1; ++run) {
    georeg::io::LasReader reader(las_path);
    georeg::io::LasPoints points;
    const auto t0 = Clock::now();
    for (std::uint64_t left = m; left > 0;) left -= reader.read_chunk(static_cast<std::size_t>(std::min<std::uint64_t>(left, args.chunk)), points);
    if (run > 0) las_m_s.push_back(since(t0));
  }
  // The same m points into one fresh whole-file PointCloud, as read_las does: like loadPCDFile, it
  // pays the first touch of every page of the cloud.
  std::vector<double> las_cloud_s;
  for (int run = 0; run < args.runs + 1; ++run) {
    const auto t0 = Clock::now();
    georeg::io::LasReader reader(las_path);
    georeg::io::LasPoints points;
    georeg::io::PointCloud cloud;
    cloud.points.reserve(m), cloud.intensity.reserve(m), cloud.time.reserve(m);
    for (std::uint64_t left = m; left > 0;) {
      left -= reader.read_chunk(static_cast<std::size_t>(std::min<std::uint64_t>(left, args.chunk)), points);
      georeg::io::append_las_points(reader.header(), points.records, 0, cloud);
    }
    if (run > 0) las_cloud_s.push_back(since(t0));
    if (cloud.size() != m) throw std::runtime_error("LAS to PointCloud: wrong point count");
  }
  std::vector<float> xyzi(4 * m);
  for (std::uint64_t i = 0; i < m; ++i) {
    const LasPoint p = make_record(i);
    xyzi[4 * i] = static_cast<float>(p.x * kScale);
    xyzi[4 * i + 1] = static_cast<float>(p.y * kScale);
    xyzi[4 * i + 2] = static_cast<float>(p.z * kScale);
    xyzi[4 * i + 3] = static_cast<float>(p.intensity);
  }
  double pcl_read_s = 0.0;
  std::string pcl_version = "PCL (not built)";
#if GEOREG_BENCH_HAVE_PCL
  {
    std::printf("PCL binary PCD: %s points ...\n", count_str(m).c_str());
    const georeg::bench::PclPcdTiming pcl = georeg::bench::pcl_pcd_write_and_read(pcd_path, xyzi, args.runs + 1);
    std::vector<double> reads(pcl.read_s.begin() + 1, pcl.read_s.end());
    pcl_read_s = median(reads);
    pcl_version = pcl.version;
  }
#else
  {
    georeg::io::PointCloud c;
    c.points.resize(m), c.intensity.resize(m);
    for (std::uint64_t i = 0; i < m; ++i) {
      c.points[i] = Eigen::Vector3d(xyzi[4 * i], xyzi[4 * i + 1], xyzi[4 * i + 2]);
      c.intensity[i] = xyzi[4 * i + 3];
    }
    georeg::io::WriteOptions o;
    o.binary = true;
    o.precision = georeg::io::CoordinatePrecision::Float32;
    georeg::io::write_pcd(pcd_path, c, o);
  }
#endif
  std::vector<double> ours_pcd_s;
  for (int run = 0; run < args.runs + 1; ++run) {
    const auto t0 = Clock::now();
    const georeg::io::PointCloud c = georeg::io::read_pcd(pcd_path);
    if (run > 0) ours_pcd_s.push_back(since(t0));
    if (c.size() != m) throw std::runtime_error("read_pcd: " + std::to_string(c.size()) + " points from " + pcd_path);
  }
  const std::string ms = count_str(m);
  if (pcl_read_s > 0) rows.push_back({"PCL loadPCDFile<PointXYZI> binary (first " + ms + ")", m, pcl_read_s, -1, "reference"});
  rows.push_back({"georeg read_pcd, same PCD file", m, median(ours_pcd_s), -1, ""});
  rows.push_back({"LAS read_chunk, same first " + ms + " points", m, median(las_m_s), -1, ""});
  rows.push_back({"LAS -> one fresh PointCloud, same " + ms + " points", m, median(las_cloud_s), -1, "like read_las"});

  // (2) Georeferencing.
  std::printf("georeferencing: %s points in HDL-64-like sweeps ...\n", count_str(args.georef_points).c_str());
  const double t_start = kGpsTime0;
  const std::vector<georeg::io::PointCloud> sweeps = make_sweeps(args.georef_points, t_start);
  const double t_end = t_start + 0.1 * sweeps.size();
  const georeg::pipeline::Georeferencer g(make_trajectory(t_start, t_end), make_T_body_scanner());
  const GeorefRun g1 = georeference_threads(g, sweeps, 1, args.runs);
  const GeorefRun g2 = georeference_threads(g, sweeps, 2, args.runs);
  if (g1.points_out != g2.points_out || g1.checksum != g2.checksum) {
    throw std::runtime_error("georeferencing differs between 1 and 2 threads");
  }
  const auto per_thread = [](const GeorefRun& r) {
    return std::string(r.points_in / r.wall_s / r.threads >= 20e6 ? ">= 20 M/s/thread: yes" : ">= 20 M/s/thread: NO");
  };
  rows.push_back({"georeference, 1 thread (per thread)", g1.points_in, g1.wall_s, -1, per_thread(g1)});
  rows.push_back({"georeference, 2 threads (per thread)", g2.points_in, g2.wall_s * 2, -1, per_thread(g2)});
  rows.push_back({"georeference, 2 threads (total)", g2.points_in, g2.wall_s, -1, ""});
  for (int threads : {1, 2}) {
    georeg::pipeline::FrameSource source;
    source.count = sweeps.size();
    source.load = [&](std::size_t i, georeg::pipeline::ScanFrame& frame) { frame.cloud = sweeps[i]; };
    georeg::pipeline::LasOutputOptions lo;
    lo.threads = threads;
    const auto t0 = Clock::now();
    const georeg::pipeline::GeoreferenceSummary s = georeg::pipeline::georeference_to_las(g, source, geo_path, lo);
    const double wall = since(t0);
    std::remove(geo_path.c_str());
    rows.push_back({"georeference_to_las (frames->LAS file), " + std::to_string(threads) + " thr, wall", s.points.points_in, wall, -1,
                    ""});
  }

  // Table.
  std::printf("\nLAS file: %s points, LAS 1.4 format 6 (30 B), %.2f GB, chunk %zu points, %s (warm page cache)\n",
              count_str(n).c_str(), w.file_bytes / 1e9, args.chunk, args.tmpdir.c_str());
  std::printf("reference: %s, first %s points as binary PCD PointXYZI (x y z float relative to the LAS offset), median of %d runs\n",
              pcl_version.c_str(), ms.c_str(), args.runs);
  std::printf("georeferencing: %llu points in %zu sweeps of 133 312 (10 Hz, 64 beams, per-point time), 200 Hz trajectory, UTM 32N, "
              "median of %d runs, %llu kept\n",
              static_cast<unsigned long long>(g1.points_in), sweeps.size(), args.runs, static_cast<unsigned long long>(g1.points_out));
  std::printf("\n| %-52s | %7s | %8s | %10s | %8s | %9s | %-38s |\n", "phase", "points", "s", "M pts/s", "peak RSS", "vs PCL", "must hold");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|\n", std::string(54, '-').c_str(), std::string(9, '-').c_str(), std::string(10, '-').c_str(),
              std::string(12, '-').c_str(), std::string(10, '-').c_str(), std::string(11, '-').c_str(), std::string(40, '-').c_str());
  const double pcl_rate = pcl_read_s > 0 ? m / pcl_read_s / 1e6 : 0.0;
  for (const Row& r : rows) {
    char rss[32] = "", ratio[32] = "-";
    if (r.rss_mb >= 0) std::snprintf(rss, sizeof rss, "%ld MB", r.rss_mb);
    if (pcl_rate > 0) std::snprintf(ratio, sizeof ratio, "%.2fx", r.mpts() / pcl_rate);
    std::printf("| %-52s | %7s | %8.3f | %10.1f | %8s | %9s | %-38s |\n", r.what.c_str(), count_str(r.points).c_str(), r.seconds, r.mpts(),
                rss, ratio, r.must.c_str());
  }
  std::printf("\nchecksum of %s records: %016llx written = read; whole write child %.1f s, read child %.1f s (generation and checksums included);\n"
              "write = into the page cache; fdatasync of the file before reading %.1f s (not in the write figure)\n",
              count_str(n).c_str(), static_cast<unsigned long long>(w.checksum), w.wall_s, rd.wall_s, sync_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_args(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
