#include "io/point_cloud_io.hpp"

#include "io/error.hpp"
#include "io/kitti_bin.hpp"
#include "io/las.hpp"
#include "io/pcd.hpp"
#include "io/ply.hpp"
#include "io/uos_3d.hpp"
#include "io/xyz_text.hpp"

#include <algorithm>
#include <cctype>

namespace georeg::io {

namespace {
/// ".las" of "Scan.LAS"; empty without an extension.
std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  std::string ext = (dot == std::string::npos || (slash != std::string::npos && dot < slash)) ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
}  // namespace

CloudFormat format_from_extension(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".bin") return CloudFormat::KittiBin;
  if (ext == ".3d") return CloudFormat::Uos3d;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv") return CloudFormat::Xyz;
  if (ext == ".las") return CloudFormat::Las;
  if (ext == ".laz") throw InputError(path, "", "LAZ not supported yet; decompress it to .las first (pdal translate, laszip)");
  throw InputError(path, "",
                   "unknown point-cloud file extension " + (ext.empty() ? std::string("(none)") : "'" + ext + "'") +
                       "; expected .pcd, .ply, .bin (KITTI), .3d (3DTK uos), .xyz, .txt, .csv or .las");
}

PointCloud read_point_cloud(const std::string& path, CloudFormat format) {
  if (format == CloudFormat::Auto) format = format_from_extension(path);
  switch (format) {
    case CloudFormat::Pcd: return read_pcd(path);
    case CloudFormat::Ply: return read_ply(path);
    case CloudFormat::KittiBin: return read_kitti_bin(path);
    case CloudFormat::Uos3d: return read_uos_3d(path);
    case CloudFormat::Xyz: return read_xyz_text(path);
    case CloudFormat::Las: return read_las(path);
    case CloudFormat::Auto: break;
  }
  throw InputError(path, "", "no reader for this format");
}

void write_point_cloud(const std::string& path, const PointCloud& cloud, const WriteOptions& options,
                       CloudFormat format) {
  if (format == CloudFormat::Auto && lower_extension(path) == ".laz") {
    throw InputError(path, "", "writing LAZ is not supported yet; write .las and compress it (laszip, pdal translate)");
  }
  if (format == CloudFormat::Auto) format = format_from_extension(path);
  switch (format) {
    case CloudFormat::Pcd: return write_pcd(path, cloud, options);
    case CloudFormat::Ply: return write_ply(path, cloud, options);
    case CloudFormat::KittiBin: return write_kitti_bin(path, cloud);
    case CloudFormat::Uos3d: return write_uos_3d(path, cloud);
    case CloudFormat::Xyz: return write_xyz_text(path, cloud);
    case CloudFormat::Las: return write_las(path, cloud);
    case CloudFormat::Auto: break;
  }
  throw InputError(path, "", "no writer for this format");
}

}  // namespace georeg::io
