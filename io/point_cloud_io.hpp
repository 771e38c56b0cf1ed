#pragma once
// Reading and writing point clouds by file format. Formats: PCD (ascii, binary,
// binary_compressed read), PLY (ascii, binary little/big endian; float or double), KITTI .bin
// (float32 x y z intensity), 3DTK/uos .3d (text "x y z" in cm, left-handed: converted at the
// edge to metres, right-handed x forward / y left / z up, see uos_3d.hpp) and xyz text/CSV.
// One header per format (pcd.hpp, ply.hpp, kitti_bin.hpp, uos_3d.hpp, xyz_text.hpp) documents it.
//
// Errors: a missing, truncated or malformed file raises io::InputError naming the file and the
// record. Writers go through AtomicFile: nothing is left on disk when writing fails.

#include "io/point_cloud.hpp"

#include <string>

namespace georeg::io {

enum class CloudFormat { Auto, Pcd, Ply, KittiBin, Uos3d, Xyz, Las };

/// Format from the file extension (.pcd .ply .bin .3d .xyz .txt .csv .las); throws InputError if unknown
/// (.laz: "LAZ not supported yet").
CloudFormat format_from_extension(const std::string& path);

/// How coordinates are stored by writers that offer a choice (PCD, PLY).
enum class CoordinatePrecision {
  Auto,     ///< float32 if every coordinate survives float32 to 0.1 mm, else float64
  Float32,  ///< refused (InputError) if a coordinate would lose more than 0.1 mm
  Float64,
};

struct WriteOptions {
  bool binary = true;  ///< ascii otherwise (PCD, PLY)
  CoordinatePrecision precision = CoordinatePrecision::Auto;
};

/// Reads a cloud; points with non-finite coordinates are kept as read (callers filter).
PointCloud read_point_cloud(const std::string& path, CloudFormat format = CloudFormat::Auto);

/// Writes every attribute the format can hold; throws InputError on failure, leaving no file.
void write_point_cloud(const std::string& path, const PointCloud& cloud,
                       const WriteOptions& options = {}, CloudFormat format = CloudFormat::Auto);

}  // namespace georeg::io
