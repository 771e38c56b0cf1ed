#pragma once
// Minimal reader of NumPy .npy arrays (format versions 1.0-3.0, NEP 1 "A simple file format for
// NumPy arrays"): little-endian float64, 1-D or 2-D, C or Fortran order. Enough for dataset
// streams stored as numpy arrays (comma2k19 `t` and `value` files); anything else (other dtypes,
// big-endian, 0-D or 3-D, object arrays) is refused with an io::InputError naming the file and
// what was found, never guessed at.
//
// Here rather than in io/ because only trajectory ingest reads it so far; it depends on nothing of
// trajectory and can move to io/ unchanged when a second user appears.

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::trajectory {

struct NpyArray {
  std::vector<std::size_t> shape;  ///< 1 or 2 entries, as in the file
  std::vector<double> data;        ///< row-major (C order) whatever the file's order

  std::size_t rows() const { return shape.empty() ? 0 : shape[0]; }
  /// 1 for a 1-D array.
  std::size_t cols() const { return shape.size() < 2 ? 1 : shape[1]; }
  double at(std::size_t row, std::size_t col = 0) const { return data[row * cols() + col]; }
  /// Column `col` as a vector (the time or value column of a stream).
  std::vector<double> column(std::size_t col = 0) const;
};

/// Reads a .npy file. Throws georeg::io::InputError for a missing file, a bad magic or header, a
/// dtype other than '<f8', a rank other than 1 or 2, or a data size that disagrees with the shape.
NpyArray read_npy(const std::string& path);

}  // namespace georeg::trajectory
