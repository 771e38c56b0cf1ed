#include "io/npy.hpp"

#include "io/error.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace georeg::trajectory {

namespace {

/// Value text of `key` in the header dict, e.g. "'<f8'" for 'descr', "(4974, 1)" for 'shape'.
std::string dict_value(const std::string& header, const std::string& key, const std::string& path) {
  const std::string quoted = "'" + key + "'";
  std::size_t pos = header.find(quoted);
  if (pos == std::string::npos) throw io::InputError(path, "header", "no '" + key + "' key");
  pos = header.find(':', pos + quoted.size());
  if (pos == std::string::npos) throw io::InputError(path, "header", "no value for '" + key + "'");
  ++pos;
  while (pos < header.size() && header[pos] == ' ') ++pos;
  std::size_t end = pos;
  if (end < header.size() && header[end] == '(') {
    end = header.find(')', end);
    if (end == std::string::npos) throw io::InputError(path, "header", "unterminated shape tuple");
    ++end;
  } else {
    while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  }
  std::string v = header.substr(pos, end - pos);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

std::vector<std::size_t> parse_shape(const std::string& text, const std::string& path) {
  std::vector<std::size_t> shape;
  std::size_t i = 1;  // after '('
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == ',')) ++i;
    if (i >= text.size() || text[i] == ')') break;
    std::size_t used = 0;
    unsigned long long n = 0;
    try {
      n = std::stoull(text.substr(i), &used);
    } catch (const std::exception&) {
      throw io::InputError(path, "header", "bad shape " + text);
    }
    shape.push_back(std::size_t(n));
    i += used;
  }
  return shape;
}

}  // namespace

std::vector<double> NpyArray::column(std::size_t col) const {
  if (col >= cols())
    throw std::out_of_range("NpyArray::column: column " + std::to_string(col) + " of " +
                            std::to_string(cols()));
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = at(r, col);
  return out;
}

NpyArray read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "", "cannot open file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  static const char kMagic[] = "\x93NUMPY";
  if (bytes.size() < 10 || bytes.compare(0, 6, kMagic, 6) != 0)
    throw io::InputError(path, "byte 0", "not a .npy file (expected the magic \\x93NUMPY)");
  const auto major = std::uint8_t(bytes[6]);
  std::size_t header_len = 0, header_start = 0;
  auto byte = [&](std::size_t i) { return std::size_t(std::uint8_t(bytes[i])); };
  if (major == 1) {
    header_len = byte(8) | byte(9) << 8;  // uint16 little-endian
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw io::InputError(path, "byte 8", "truncated header length");
    header_len = byte(8) | byte(9) << 8 | byte(10) << 16 | byte(11) << 24;
    header_start = 12;
  } else {
    throw io::InputError(path, "byte 6", "format version " + std::to_string(major) +
                                             " not supported (expected 1, 2 or 3)");
  }
  if (header_start + header_len > bytes.size())
    throw io::InputError(path, "header", "truncated: header of " + std::to_string(header_len) +
                                             " bytes, file of " + std::to_string(bytes.size()));
  const std::string header = bytes.substr(header_start, header_len);

  const std::string descr = dict_value(header, "descr", path);
  if (descr != "'<f8'")
    throw io::InputError(path, "header", "dtype " + descr +
                                             " not supported; expected '<f8' (little-endian float64)");
  const std::string order = dict_value(header, "fortran_order", path);
  if (order != "True" && order != "False")
    throw io::InputError(path, "header", "fortran_order = " + order + ", expected True or False");
  NpyArray a;
  a.shape = parse_shape(dict_value(header, "shape", path), path);
  if (a.shape.size() != 1 && a.shape.size() != 2)
    throw io::InputError(path, "header", std::to_string(a.shape.size()) +
                                             "-D array; expected a 1-D or 2-D array");

  const std::size_t count = a.shape.size() == 1 ? a.shape[0] : a.shape[0] * a.shape[1];
  const std::size_t data_start = header_start + header_len;
  if (bytes.size() - data_start != count * 8)
    throw io::InputError(path, "data", std::to_string(bytes.size() - data_start) +
                                           " data bytes; shape needs " + std::to_string(count * 8));
  a.data.resize(count);
  const std::size_t rows = a.rows(), cols = a.cols();
  for (std::size_t i = 0; i < count; ++i) {
    // Assemble the little-endian bytes explicitly: correct on any host byte order.
    std::uint64_t u = 0;
    for (int k = 7; k >= 0; --k) u = u << 8 | byte(data_start + 8 * i + std::size_t(k));
    double v;
    std::memcpy(&v, &u, sizeof v);
    // Fortran order stores column by column: element i is (i % rows, i / rows).
    const std::size_t dst = order == "True" && cols > 1 ? (i % rows) * cols + i / rows : i;
    a.data[dst] = v;
  }
  return a;
}

}  // namespace georeg::trajectory
