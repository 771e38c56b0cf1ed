#pragma once
// Target coordinates as a small CSV file: one target centre per line, `id,x,y,z` or
// `id,x,y,z,sigma_x,sigma_y,sigma_z` (metres, in the frame of the scan or of the control
// network the file belongs to). Lines that are empty or start with '#' are skipped; the first
// other line may be the header `id,x,y,z[,sigma_x,sigma_y,sigma_z]` (recognised by its first field
// "id"). This is what a surveyor exports from a target list or a control-point file; the
// registration reads it for `georeg register --coarse targets`.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace georeg::io {

struct TargetRecord {
  int id = 0;                                         ///< >= 0, unique within a file
  Eigen::Vector3d position = Eigen::Vector3d::Zero(); ///< [m]
  bool has_sigma = false;                             ///< the line gave sigma_x,sigma_y,sigma_z
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();    ///< per-axis standard deviation [m], > 0 when given
};

/// Reads a target CSV. Throws InputError naming the file, the line and what was expected for a
/// missing or empty file, a line with other than 4 or 7 fields, a bad id (not a non-negative
/// integer, or repeated), a coordinate that is not a finite number, a sigma that is not finite and
/// positive, or a file without any target.
std::vector<TargetRecord> read_target_csv(const std::string& path);

/// Writes the header and one line per target, with the sigma columns when the targets have them
/// (all or none), through a temporary file; numbers in their shortest exact form, so a file read
/// back gives the same values. Throws std::invalid_argument if some targets have sigmas and others
/// not; InputError if the file cannot be written.
void write_target_csv(const std::string& path, const std::vector<TargetRecord>& targets);

}  // namespace georeg::io
