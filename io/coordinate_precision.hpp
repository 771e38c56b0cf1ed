#pragma once
// The float32-or-float64 decision for writers that offer both (PCD, PLY; KITTI .bin is float32
// only). float32 has a 24-bit mantissa: at UTM northings (~5.4e6 m) its spacing is 0.5 m, so
// world coordinates must go to float64 or the file silently loses the survey.

#include "io/point_cloud.hpp"
#include "io/point_cloud_io.hpp"

#include <string>

namespace georeg::io {

/// Largest coordinate change float32 storage may cause and still count as lossless [m].
constexpr double kFloat32Tolerance = 1e-4;

/// True if coordinates are to be written as float32. Auto: float32 when every finite coordinate
/// survives float32 within kFloat32Tolerance. Float32 when that does not hold throws InputError
/// naming `path` and the first offending point.
bool use_float32_coordinates(const PointCloud& cloud, CoordinatePrecision precision, const std::string& path);

}  // namespace georeg::io
