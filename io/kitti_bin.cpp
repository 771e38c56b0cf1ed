#include "io/kitti_bin.hpp"

#include "io/binary_field.hpp"
#include "io/coordinate_precision.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"

#include <algorithm>

namespace georeg::io {

namespace {
constexpr std::size_t kRecordBytes = 16;
constexpr const char* kKittiExpected = "float32 x y z reflectance records";

std::vector<BinaryField> kitti_layout() {
  std::size_t stride = 0;
  return layout_fields({FieldTarget::X, FieldTarget::Y, FieldTarget::Z, FieldTarget::Intensity},
                       [](FieldTarget) { return ScalarType::Float32; }, stride);
}
}  // namespace

PointCloud read_kitti_bin(const std::string& path) {
  return read_kitti_bin_bytes(read_file_bytes(path, kKittiExpected), path);
}

PointCloud read_kitti_bin_bytes(std::string_view bytes, const std::string& name) {
  require_non_empty(bytes, name, kKittiExpected);
  if (bytes.size() % kRecordBytes != 0) {
    throw InputError(name, "",
                     "file size " + std::to_string(bytes.size()) +
                         " bytes is not a multiple of 16 (float32 x y z reflectance per point): truncated or not a KITTI scan");
  }
  const std::size_t n = bytes.size() / kRecordBytes;
  PointCloud cloud;
  allocate_fields(cloud, n, {FieldTarget::X, FieldTarget::Y, FieldTarget::Z, FieldTarget::Intensity});
  decode_records(bytes.data(), kRecordBytes, n, kitti_layout(), Endian::Little, cloud);
  if (n > 0 && std::none_of(cloud.points.begin(), cloud.points.end(), [](const Eigen::Vector3d& p) { return p.allFinite(); })) {
    cloud.warnings.push_back(name + ": all " + std::to_string(n) + " points have a NaN or infinite coordinate");
  }
  return cloud;
}

void write_kitti_bin(const std::string& path, const PointCloud& cloud) {
  require_consistent(cloud, path);
  use_float32_coordinates(cloud, CoordinatePrecision::Float32, path);  // throws if lossy
  std::vector<BinaryField> fields = kitti_layout();
  if (!cloud.has_intensity()) fields.pop_back();  // encode_records zero-fills: reflectance 0.0f
  std::string bytes;
  encode_records(cloud, fields, kRecordBytes, bytes);
  write_file_bytes(path, bytes);
}

}  // namespace georeg::io
