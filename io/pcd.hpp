#pragma once
// PCD (Point Cloud Library) files.
//
// Reader: header VERSION 0.5 / 0.6 / 0.7 (VIEWPOINT and COUNT optional), DATA ascii, binary and
// binary_compressed (LZF, fields stored column by column, "_" padding fields not stored, as PCL
// writes them). FIELDS with SIZE/TYPE/COUNT of F4 F8 I1 I2 I4 I8 U1 U2 U4 U8; x y z required;
// intensity, time/timestamp/t, ring, rgb/rgba (packed 0x00RRGGBB in a float or uint32) and
// normal_x/y/z are kept, other fields (any COUNT) skipped. Organised clouds (HEIGHT > 1) come back
// row by row with their NaN points kept. Binary data is little-endian, as PCL writes it.
//
// Writer: VERSION 0.7, DATA binary or ascii; x y z (and normals) F4 or F8 per
// WriteOptions::precision, intensity F4, time F8, ring U2, rgb packed F4, each only if present.

#include "io/point_cloud.hpp"
#include "io/point_cloud_io.hpp"

#include <string>
#include <string_view>

namespace georeg::io {

/// Throws InputError naming the file and the header line / data line / point on bad input.
PointCloud read_pcd(const std::string& path);

/// read_pcd on a PCD file already in memory (read_pcd reads the file, then calls this). `name`
/// stands for the file in error messages. Throws InputError on bad input, empty `bytes` included.
PointCloud read_pcd_bytes(std::string_view bytes, const std::string& name);

/// Throws InputError (leaving no file) if Float32 is forced on coordinates it would damage.
void write_pcd(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

}  // namespace georeg::io
