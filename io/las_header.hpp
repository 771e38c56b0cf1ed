#pragma once
// The LAS public header block and its variable-length records (ASPRS LAS 1.4 R15, §2.4 public
// header block, §2.5 VLRs, §2.6 point data offset, §2.7 EVLRs), versions 1.0–1.4.
//
// Fields are kept as the file stores them (raw integers, legacy 32-bit counts next to the 1.4
// 64-bit ones) so a file read and written again keeps its header facts. The helpers decode the
// records georeg needs: the OGC WKT CRS (§2.5.1, LASF_Projection 2112), GeoTIFF keys (LASF_Projection
// 34735/34736/34737) and extra-bytes descriptors (§2.5.2.4, LASF_Spec record 4).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::io {

/// A VLR (§2.5, 54-byte header) or EVLR (§2.7, 60-byte header: 64-bit payload length).
struct LasVlr {
  std::uint16_t reserved = 0;
  std::string user_id;      ///< up to 16 chars, NUL padding stripped
  std::uint16_t record_id = 0;
  std::string description;  ///< up to 32 chars, NUL padding stripped
  std::string payload;      ///< the record's bytes after its header

  bool operator==(const LasVlr& o) const {
    return reserved == o.reserved && user_id == o.user_id && record_id == o.record_id &&
           description == o.description && payload == o.payload;
  }
};

/// Global encoding bits (§2.4, table 4).
constexpr std::uint16_t kLasAdjustedStandardGpsTime = 0x0001;  ///< GPS time = GPS week time if clear, adjusted standard (GPS s − 1e9) if set
constexpr std::uint16_t kLasWaveformInternal = 0x0002;
constexpr std::uint16_t kLasWaveformExternal = 0x0004;
constexpr std::uint16_t kLasSyntheticReturnNumbers = 0x0008;
constexpr std::uint16_t kLasWkt = 0x0010;  ///< CRS given as WKT (required for formats 6–10)

struct LasHeader {
  std::uint16_t file_source_id = 0;
  std::uint16_t global_encoding = 0;
  std::array<std::uint8_t, 16> project_guid{};
  std::uint8_t version_major = 1;
  std::uint8_t version_minor = 2;
  std::string system_identifier;    ///< 32 chars, NUL padding stripped
  std::string generating_software;  ///< 32 chars, NUL padding stripped
  std::uint16_t creation_day = 0;   ///< day of year
  std::uint16_t creation_year = 0;
  std::uint16_t header_size = 227;
  std::uint32_t point_data_offset = 227;
  std::uint32_t vlr_count = 0;
  std::uint8_t point_format = 0;    ///< 0–10, compression bits removed
  std::uint16_t point_record_length = 20;
  std::uint32_t legacy_point_count = 0;
  std::array<std::uint32_t, 5> legacy_points_by_return{};
  std::array<double, 3> scale{0.01, 0.01, 0.01};
  std::array<double, 3> offset{0, 0, 0};
  std::array<double, 3> max{0, 0, 0};  ///< as stored (x, y, z); some writers store raw integers
  std::array<double, 3> min{0, 0, 0};
  std::uint64_t waveform_start = 0;  ///< 1.3+: start of the waveform data packet record
  std::uint64_t evlr_start = 0;      ///< 1.4
  std::uint32_t evlr_count = 0;      ///< 1.4
  std::uint64_t point_count = 0;     ///< the count that holds: 1.4's 64-bit field, else the legacy one
  std::array<std::uint64_t, 15> points_by_return{};  ///< likewise (legacy: first 5 used)

  std::vector<LasVlr> vlrs;
  /// Header fields accepted but suspect (a negative or denormal scale factor), one line each.
  std::vector<std::string> warnings;
  std::vector<LasVlr> evlrs;  ///< 1.4 EVLRs; in 1.3 the waveform data packet record, if any

  bool at_least(int minor) const { return version_major > 1 || version_minor >= minor; }
  std::string version() const { return std::to_string(version_major) + "." + std::to_string(version_minor); }
  bool adjusted_standard_gps_time() const { return (global_encoding & kLasAdjustedStandardGpsTime) != 0; }
};

/// Size of the public header block each minor version defines (§2.4): 227 (1.0–1.2), 235, 375.
std::uint16_t las_header_size(int version_minor);
/// Minimum record length of point data record format 0–10 (§2.6, tables 7–17); 0 if unknown.
std::uint16_t las_point_record_min_length(int format);
/// True if the format exists in that minor version (0–1 since 1.0, 2–3 since 1.2, 4–5 since 1.3, 6–10 since 1.4).
bool las_format_allowed(int format, int version_minor);

/// Parses the public header block at the start of `bytes` (at least the first 375 bytes of the
/// file, or all of it) and checks its fields against `file_size`, except the point count and
/// EVLR start (check_las_point_data: a LAZ file's count does not fit its size, and the laszip VLR
/// must be seen first to say why). VLRs and EVLRs are not read. Throws InputError naming `name`
/// and the field; LAZ files raise "LAZ not supported yet".
LasHeader parse_las_header(std::string_view bytes, std::uint64_t file_size, const std::string& name);

/// Checks that the point records (count · record length) and the EVLR start fit in `file_size`.
void check_las_point_data(const LasHeader& header, std::uint64_t file_size, const std::string& name);

/// Parses the VLRs from `bytes` = the file's first point_data_offset bytes into header.vlrs.
/// Throws InputError if a VLR runs past the point data offset, or for a laszip VLR.
void parse_las_vlrs(std::string_view bytes, LasHeader& header, const std::string& name);

/// Parses the EVLRs from `tail` = the file's bytes from `tail_start` on into header.evlrs.
void parse_las_evlrs(std::string_view tail, std::uint64_t tail_start, LasHeader& header, const std::string& name);
/// Where the EVLRs start (1.4: evlr_start, 1.3: waveform_start), 0 if there are none.
std::uint64_t las_evlr_offset(const LasHeader& header);

/// The header block (header_size bytes) followed by the VLRs, as the writer stores them.
std::string encode_las_header(const LasHeader& header);
/// One EVLR with its 60-byte header.
std::string encode_las_evlr(const LasVlr& evlr);

// ---- helpers for records with a defined meaning -------------------------------------------------

/// The OGC WKT CRS string (LASF_Projection 2112, trailing NULs removed), if present.
std::optional<std::string> las_wkt(const LasHeader& header);
/// A LASF_Projection 2112 record holding `wkt` (NUL-terminated, as §2.5.1 asks).
LasVlr make_las_wkt_vlr(const std::string& wkt);

/// GeoTIFF keys (GeoKeyDirectoryTag 34735 parsed; 34736 doubles and 34737 ASCII params kept).
struct GeoKeyEntry {
  std::uint16_t key_id, tiff_tag_location, count, value_offset;
};
struct GeoTiffKeys {
  std::uint16_t key_directory_version = 1, key_revision = 1, minor_revision = 0;
  std::vector<GeoKeyEntry> keys;
  std::vector<double> double_params;  ///< 34736
  std::string ascii_params;           ///< 34737
};
/// GeoTIFF keys, if a 34735 record is present. Throws InputError if it is shorter than its key count says.
std::optional<GeoTiffKeys> las_geotiff_keys(const LasHeader& header, const std::string& name);

/// One extra-bytes descriptor (§2.5.2.4, table 24: 192 bytes). Numeric fields kept as raw 8-byte
/// slots (their type follows data_type); `size` is the bytes the field takes in each point.
struct LasExtraBytes {
  std::uint8_t data_type = 0;  ///< 0 = undocumented bytes (length in `options`), 1–10 = u8..f64
  std::uint8_t options = 0;
  std::string name;
  std::string description;
  std::array<std::array<std::uint8_t, 8>, 3> no_data{}, min{}, max{};
  std::array<double, 3> scale{}, offset{};
  std::size_t size = 0;
};
/// The extra-bytes descriptors of LASF_Spec record 4, if present (empty otherwise).
std::vector<LasExtraBytes> las_extra_bytes(const LasHeader& header, const std::string& name);

}  // namespace georeg::io
