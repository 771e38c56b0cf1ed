#pragma once
// PLY (Stanford polygon) files, the vertex element as a point cloud.
//
// Reader: format ascii 1.0, binary_little_endian 1.0, binary_big_endian 1.0; comment and obj_info
// lines; elements in any order (those before "vertex" are skipped record by record, list
// properties included; those after it are not needed and not read). Vertex properties of type
// char uchar short ushort int uint float double (or int8 ... float64); x y z required; kept:
// intensity / scalar_intensity / reflectance, time / timestamp / gps_time, ring, red green blue,
// nx ny nz; others (and vertex list properties) skipped.
//
// Writer: ascii or binary_little_endian; x y z (and nx ny nz) float or double per
// WriteOptions::precision, intensity float, time double, ring ushort, red green blue uchar.

#include "io/point_cloud.hpp"
#include "io/point_cloud_io.hpp"

#include <string>
#include <string_view>

namespace georeg::io {

/// Throws InputError naming the file and the header line / data line / point on bad input.
PointCloud read_ply(const std::string& path);

/// read_ply on a PLY file already in memory (read_ply reads the file, then calls this). `name`
/// stands for the file in error messages. Throws InputError on bad input, empty `bytes` included.
PointCloud read_ply_bytes(std::string_view bytes, const std::string& name);

/// Throws InputError (leaving no file) if Float32 is forced on coordinates it would damage.
void write_ply(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

}  // namespace georeg::io
