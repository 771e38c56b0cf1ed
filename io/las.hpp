#pragma once
// LAS point data (ASPRS LAS 1.4 R15, §2.6 point data records, formats 0–10): a LAS-faithful record
// type, a streaming reader and writer, and conversion to and from georeg's PointCloud.
//
// Reading: versions 1.0–1.4, formats 0–10, extra bytes kept raw, VLRs and EVLRs kept. Writing:
// versions 1.2–1.4 from a cloud (write_las); LasWriter writes back any header LasReader read
// (1.0–1.4), so read → write → read keeps records and header facts. LAZ (LASzip-compressed) files
// raise InputError "LAZ not supported yet".
//
// PointCloud mapping: xyz = raw · scale + offset [file units, usually m]; intensity; time = GPS time
// (GPS week seconds, or adjusted standard GPS time = GPS seconds − 1e9 when global encoding bit 0
// is set: LasHeader::adjusted_standard_gps_time()); rgb 16-bit → 8-bit by >> 8, unless every
// channel value of the file is < 256 (writers that store 8-bit colour unscaled), then kept as is.

#include "io/las_header.hpp"
#include "io/point_cloud.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::io {

/// One point data record, fields as stored (§2.6 tables 7–17). Absent fields of a format are 0.
struct LasPoint {
  std::int32_t x = 0, y = 0, z = 0;  ///< raw: coordinate = raw · scale + offset
  std::uint16_t intensity = 0;
  std::uint8_t return_number = 0;       ///< 3 bits (formats 0–5) or 4 bits (6–10)
  std::uint8_t number_of_returns = 0;
  std::uint8_t classification = 0;      ///< 5 bits (0–5) or 8 bits (6–10)
  std::uint8_t classification_flags = 0;///< bit 0 synthetic, 1 key-point, 2 withheld, 3 overlap (6–10 only)
  std::uint8_t scanner_channel = 0;     ///< 6–10 only
  bool scan_direction = false;
  bool edge_of_flight_line = false;
  std::uint8_t user_data = 0;
  std::int16_t scan_angle = 0;          ///< 0–5: scan angle rank [deg]; 6–10: units of 0.006° (las_scan_angle_deg)
  std::uint16_t point_source_id = 0;
  double gps_time = 0;                  ///< formats 1 and 3–10
  std::uint16_t red = 0, green = 0, blue = 0;  ///< formats 2, 3, 5, 7, 8, 10
  std::uint16_t nir = 0;                ///< formats 8, 10
  std::uint8_t wave_descriptor_index = 0;      ///< formats 4, 5, 9, 10 (waveform packet, §2.6.5)
  std::uint64_t wave_offset = 0;
  std::uint32_t wave_size = 0;
  float wave_return_location = 0, wave_dx = 0, wave_dy = 0, wave_dz = 0;

  bool operator==(const LasPoint& o) const;
};

/// A default record to reset one with: `p = kBlankLasPoint` is a few vector stores, where
/// `p = LasPoint{}` compiles to one `rep stos` per record, whose start-up cost dominated the read
/// path (georeg_bench_las measures it).
inline constexpr LasPoint kBlankLasPoint{};

/// Scan angle in degrees for either encoding.
inline double las_scan_angle_deg(const LasPoint& p, int format) {
  return format >= 6 ? 0.006 * p.scan_angle : static_cast<double>(p.scan_angle);
}

bool las_format_has_gps_time(int format);
bool las_format_has_rgb(int format);

/// A run of records with their extra bytes (record length − format minimum bytes each, kept raw).
struct LasPoints {
  std::vector<LasPoint> records;
  std::size_t extra_bytes_per_point = 0;
  std::string extra_bytes;  ///< records.size() · extra_bytes_per_point bytes, record order
  std::size_t size() const { return records.size(); }
};

/// Streams a LAS file: the header, VLRs and EVLRs on opening, then points chunk by chunk. Memory
/// is bounded by the chunk (and the EVLR payloads, which are kept whole).
class LasReader {
 public:
  /// Opens and checks the file; throws InputError naming it and the bad header field.
  explicit LasReader(const std::string& path);
  /// Reads from memory (tests, fuzzing); `bytes` must outlive the reader.
  LasReader(std::string_view bytes, const std::string& name);
  ~LasReader();
  LasReader(const LasReader&) = delete;
  LasReader& operator=(const LasReader&) = delete;

  const LasHeader& header() const { return header_; }
  const std::string& name() const { return name_; }
  std::uint64_t points_left() const { return header_.point_count - next_; }

  /// Decodes up to max_points next records into `out` (replaced); returns how many, 0 at the end.
  std::size_t read_chunk(std::size_t max_points, LasPoints& out);

 private:
  void open_common(std::uint64_t file_size);
  void read_at(std::uint64_t offset, std::size_t n, std::string& dst) const;

  std::string name_;
  int fd_ = -1;
  std::string_view memory_;
  LasHeader header_;
  std::uint64_t next_ = 0;
  std::string buffer_;
};

/// Writes a LAS file chunk by chunk: point count, counts by return and min/max are computed from
/// the records and patched into the header on close(). The file appears (renamed from a temporary)
/// only when close() succeeds; a writer destroyed without close() leaves nothing.
class LasWriter {
 public:
  /// `header` gives version, point format, record length, scale, offset, text fields, VLRs and
  /// EVLRs; counts, bounds, offsets and header size are set by the writer. Throws InputError if
  /// the header cannot be written (format not in that version, record length too small, ...).
  LasWriter(const std::string& path, const LasHeader& header);
  ~LasWriter();
  LasWriter(const LasWriter&) = delete;
  LasWriter& operator=(const LasWriter&) = delete;

  /// Appends records; `points.extra_bytes_per_point` must match the header's record length.
  void write(const LasPoints& points);
  /// Appends the EVLRs, patches the header and renames the file into place.
  void close();
  const LasHeader& header() const { return header_; }

 private:
  struct Impl;
  std::string path_;
  LasHeader header_;
  std::unique_ptr<Impl> impl_;
};

/// A whole file: header and every record.
struct LasFile {
  LasHeader header;
  LasPoints points;
};
LasFile read_las_file(const std::string& path);
/// Writes `file.points` with `file.header` as LasWriter does.
void write_las_file(const std::string& path, const LasFile& file);

/// Options for writing a PointCloud. Coordinates are stored as int32 with scale = resolution and
/// offset = a round value at or below the minimum (§2.4 scale/offset), so no coordinate moves more
/// than resolution / 2; a cloud too wide for int32 at that resolution is refused (InputError).
struct LasWriteOptions {
  int version_minor = 4;     ///< 2, 3 or 4 (LAS 1.2–1.4)
  int point_format = -1;     ///< -1: chosen from the cloud (1.4: 6 or 7; 1.2/1.3: 0–3), else 0–10 as the version allows
  double resolution = 1e-4;  ///< [m] scale factor of x, y, z
  std::string wkt;           ///< OGC WKT CRS written as LASF_Projection 2112 (sets global encoding bit 4)
  bool adjusted_standard_gps_time = false;  ///< global encoding bit 0: cloud.time is GPS seconds − 1e9
  std::string system_identifier = "georeg";
  std::string generating_software = "georeg 0.1.0";

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Reads every point into a PointCloud (see the mapping at the top of this file).
PointCloud read_las(const std::string& path);
/// Same from memory (fuzzing); `name` appears in errors.
PointCloud read_las_bytes(std::string_view bytes, const std::string& name);
/// Converts records into cloud points (appended). rgb_shift: 8 for 16-bit colour, 0 for 8-bit.
void append_las_points(const LasHeader& header, const std::vector<LasPoint>& records, int rgb_shift, PointCloud& cloud);

/// Writes a cloud: intensity (rounded, clamped to 0–65535), time as GPS time, rgb 8-bit → 16-bit
/// by · 257; return number and number of returns 1. Throws InputError on failure, leaving no file.
void write_las(const std::string& path, const PointCloud& cloud, const LasWriteOptions& options = {});

}  // namespace georeg::io
