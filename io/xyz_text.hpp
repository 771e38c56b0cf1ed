#pragma once
// Plain-text point lists (.xyz .txt .csv): one point per line, values separated by whitespace
// and/or commas. Lines starting with '#' or '//' and blank lines are ignored.
//
// Columns: if the first other line starts with a non-number it is a header of column names,
// mapped by name (x y z, intensity, time, ring, r g b / red green blue, nx ny nz, and the aliases
// of cloud_fields.hpp; unknown names are skipped columns; x y z required). Without a header the
// columns are x y z [intensity], further columns ignored.
//
// Writer: a header line "x,y,z[,intensity][,time][,ring][,r,g,b][,nx,ny,nz]", then comma-separated
// values in the shortest form that reads back exactly (double coordinates round-trip bit for bit).

#include "io/point_cloud.hpp"

#include <string>
#include <string_view>

namespace georeg::io {

/// Throws InputError naming the file and line on bad input.
PointCloud read_xyz_text(const std::string& path);

/// read_xyz_text on text already in memory (read_xyz_text reads the file, then calls this).
/// `name` stands for the file in error messages.
PointCloud read_xyz_text_bytes(std::string_view bytes, const std::string& name);

void write_xyz_text(const std::string& path, const PointCloud& cloud);

}  // namespace georeg::io
