// `georeg convert IN OUT`: between the point-cloud formats georeg reads and writes (by extension:
// PCD, PLY, KITTI .bin, 3DTK .3d, xyz/txt/csv text, LAS). What a target cannot hold:
//   PCD, PLY, text: everything of georeg's PointCloud is kept (xyz, intensity, time, ring, colour,
//                   normals);
//   LAS:            intensity, time (GPS time) and colour kept; ring and normals dropped;
//   KITTI .bin:     float32 xyz and intensity only (a cloud that float32 would move > 0.1 mm is refused);
//   3DTK .3d:       xyz (cm) and intensity (reflectance) only.
// From LAS to another format, the LAS-only record fields (classification, return numbers, scan
// angle, point source id, user data, extra bytes) and the CRS are dropped as well. LAS to LAS is
// copied record by record, streaming: every field, VLR and EVLR is kept.
// The summary names what was dropped, so a lossy conversion is never silent.

#include "apps/commands.hpp"

#include "io/las.hpp"
#include "io/point_cloud_io.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace georeg::apps {

namespace {

struct ConvertArgs {
  std::string in, out;
  bool ascii = false;
  std::string precision = "auto";
};

struct Holds {
  bool intensity, time, ring, rgb, normals;
};

Holds format_holds(io::CloudFormat f) {
  switch (f) {
    case io::CloudFormat::Las: return {true, true, false, true, false};
    case io::CloudFormat::KittiBin:
    case io::CloudFormat::Uos3d: return {true, false, false, false, false};
    default: return {true, true, true, true, true};  // PCD, PLY, text
  }
}

/// The attributes of `cloud` the target format drops, e.g. "ring, normals".
std::string dropped_attributes(const io::PointCloud& cloud, io::CloudFormat target, bool from_las) {
  const Holds h = format_holds(target);
  std::vector<std::string> d;
  if (cloud.has_intensity() && !h.intensity) d.push_back("intensity");
  if (cloud.has_time() && !h.time) d.push_back("time");
  if (cloud.has_ring() && !h.ring) d.push_back("ring");
  if (cloud.has_rgb() && !h.rgb) d.push_back("colour");
  if (cloud.has_normals() && !h.normals) d.push_back("normals");
  if (from_las) d.push_back("LAS record fields (classification, returns, scan angle, point source id) and CRS");
  std::string s;
  for (const std::string& x : d) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "nothing" : s;
}

int copy_las(const ConvertArgs& a) {
  io::LasReader reader(a.in);
  io::LasWriter writer(a.out, reader.header());
  io::LasPoints chunk;
  std::uint64_t n = 0;
  while (reader.read_chunk(1 << 16, chunk) > 0) {
    writer.write(chunk);
    n += chunk.size();
  }
  writer.close();
  std::printf("georeg convert: %s -> %s: %llu points (LAS %s, point format %d), dropped: nothing\n", a.in.c_str(),
              a.out.c_str(), static_cast<unsigned long long>(n), reader.header().version().c_str(), reader.header().point_format);
  return 0;
}

int run_convert(const ConvertArgs& a) {
  const io::CloudFormat from = io::format_from_extension(a.in), to = io::format_from_extension(a.out);
  if (from == io::CloudFormat::Las && to == io::CloudFormat::Las) return copy_las(a);
  const io::PointCloud cloud = io::read_point_cloud(a.in, from);
  for (const std::string& w : cloud.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  io::WriteOptions w;
  w.binary = !a.ascii;
  w.precision = a.precision == "float32"   ? io::CoordinatePrecision::Float32
                : a.precision == "float64" ? io::CoordinatePrecision::Float64
                                           : io::CoordinatePrecision::Auto;
  io::write_point_cloud(a.out, cloud, w, to);
  std::printf("georeg convert: %s -> %s: %zu points, dropped: %s\n", a.in.c_str(), a.out.c_str(), cloud.size(),
              dropped_attributes(cloud, to, from == io::CloudFormat::Las).c_str());
  return 0;
}

}  // namespace

void add_convert_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a point cloud between PCD, PLY, KITTI .bin, 3DTK .3d, xyz text and LAS");
  cmd->add_option("in", a->in, "input cloud (format by extension)")->required();
  cmd->add_option("out", a->out, "output cloud (format by extension; attributes it cannot hold are reported)")->required();
  cmd->add_flag("--ascii", a->ascii, "PCD / PLY: ascii instead of binary");
  cmd->add_option("--precision", a->precision, "PCD / PLY coordinates: auto (float32 if lossless to 0.1 mm), float32 or float64")
      ->check(CLI::IsMember({"auto", "float32", "float64"}));
  cmd->footer("Example:\n  georeg convert scan.pcd scan.las");
  cmd->callback([&run, a]() { run = [a]() { return run_convert(*a); }; });
}

}  // namespace georeg::apps
