// LAS reader and writer against the real files of las_laz_samples (header facts from its README),
// record-identical round trips, LAZ refusal, UTM precision, streaming and malformed headers.

#include "io/las.hpp"
#include "io/point_cloud_io.hpp"
#include "io_test_util.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace georeg::io {
namespace {

using test::data_path;
using test::expect_input_error;
using test::ScratchDir;

std::string sample(const std::string& name) { return data_path("pointclouds/las_laz_samples/" + name); }

struct Facts {
  const char* file;
  int minor, format, record_length;
  std::uint64_t count;
  int header_size, vlrs;
  double scale;
  std::array<double, 3> min, max;  // from the README table (2 or 3 decimals)
};

constexpr std::array<double, 3> kSimpleMin{635619.85, 848899.70, 406.59}, kSimpleMax{638982.55, 853535.43, 586.38};
constexpr std::array<double, 3> k14Min{1694038.446, 1816492.706, 5592.750}, k14Max{1694539.677, 1816497.976, 5599.070};

const Facts kFacts[] = {
    {"pdal/simple.las", 2, 3, 34, 1065, 227, 0, 0.01, kSimpleMin, kSimpleMax},
    {"pdal/1.2-with-color.las", 2, 3, 34, 1065, 227, 0, 0.01, kSimpleMin, kSimpleMax},
    {"pdal/100-points.las", 2, 3, 34, 100, 227, 0, 0.01, {635717.85, 848953.74, 409.19}, {638944.95, 853483.30, 530.61}},
    {"pdal/autzen_trim.las", 2, 3, 34, 110000, 227, 5, 0.01, {636001.76, 848935.20, 406.26}, {637179.22, 849497.90, 520.51}},
    {"pdal/4_6_crop.las", 2, 3, 34, 23875, 227, 2, 0.01, {1639600.00, 1454500.02, 7077.92}, {1639799.98, 1454700.00, 7139.70}},
    {"pdal/mvk-thin.las", 2, 1, 28, 6280, 227, 5, 0.01, {2045001.76, 1267501.19, 95.79}, {2049993.92, 1272499.79, 228.73}},
    {"pdal/extrabytes.las", 4, 3, 61, 1065, 375, 1, 0.01, kSimpleMin, kSimpleMax},
    {"pdal/test1_4.las", 4, 6, 30, 1000, 375, 2, 0, k14Min, k14Max},
    {"laspy/1_4_w_evlr.las", 4, 6, 30, 1000, 375, 2, 0, k14Min, k14Max},
    {"laspy/simple1_1.las", 1, 1, 28, 1065, 227, 0, 0.01, kSimpleMin, kSimpleMax},
    {"laspy/simple1_3.las", 3, 4, 57, 999, 235, 5, 0.001, {-235434.519, 5800843.145, 265.094}, {-234935.841, 5800946.249, 273.811}},
};

// Decoded-point bounds, the header's (stale or raw) aside.
void point_bounds(const LasFile& f, std::array<double, 3>& lo, std::array<double, 3>& hi) {
  lo.fill(INFINITY);
  hi.fill(-INFINITY);
  for (const LasPoint& p : f.points.records) {
    const double v[3] = {p.x * f.header.scale[0] + f.header.offset[0], p.y * f.header.scale[1] + f.header.offset[1],
                         p.z * f.header.scale[2] + f.header.offset[2]};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  }
}

TEST(Las, RealFilesMatchReadme) {
  for (const Facts& f : kFacts) {
    SCOPED_TRACE(f.file);
    const LasFile file = read_las_file(sample(f.file));
    const LasHeader& h = file.header;
    EXPECT_EQ(h.version_major, 1);
    EXPECT_EQ(h.version_minor, f.minor);
    EXPECT_EQ(h.point_format, f.format);
    EXPECT_EQ(h.point_record_length, f.record_length);
    EXPECT_EQ(h.point_count, f.count);
    EXPECT_EQ(file.points.size(), f.count);
    EXPECT_EQ(h.header_size, f.header_size);
    EXPECT_EQ(h.vlrs.size(), static_cast<std::size_t>(f.vlrs));
    if (f.scale > 0) {
      for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(h.scale[a], f.scale);
    }
    std::array<double, 3> lo, hi;
    point_bounds(file, lo, hi);
    const bool raw_quirk = std::string(f.file) == "laspy/simple1_3.las";
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(lo[a], f.min[a], 1e-3) << "axis " << a;
      EXPECT_NEAR(hi[a], f.max[a], 1e-3) << "axis " << a;
      if (!raw_quirk) {  // "bbox ok": the header agrees with the decoded points
        EXPECT_NEAR(h.min[a], lo[a], 1e-6 * std::abs(lo[a]) + 1e-9);
        EXPECT_NEAR(h.max[a], hi[a], 1e-6 * std::abs(hi[a]) + 1e-9);
      }
    }
    if (raw_quirk) {
      // The documented quirk: header min/max hold the raw integers, not coordinates.
      EXPECT_DOUBLE_EQ(h.min[0], -235434519.0);
      EXPECT_DOUBLE_EQ(h.min[1], 800843145.0);
      EXPECT_DOUBLE_EQ(h.min[2], 265094.0);
      EXPECT_DOUBLE_EQ(h.offset[1], 5000000.0);
      ASSERT_EQ(h.evlrs.size(), 1u);  // the waveform data packet record: the 160 bytes after the points
      EXPECT_EQ(h.evlrs[0].record_id, 65535);
      EXPECT_EQ(h.evlrs[0].payload.size() + 60, 160u);
    }
  }
}

TEST(Las, SpecialRecords) {
  // test1_4: non-decimal scale, offsets and signed raw integers of both signs.
  LasFile t = read_las_file(sample("pdal/test1_4.las"));
  EXPECT_NEAR(t.header.scale[0], 1.16e-6, 0.01e-6);
  EXPECT_NEAR(t.header.scale[2], 1.0e-6, 0.01e-6);
  EXPECT_NEAR(t.header.offset[0], 1692500.352, 1e-3);
  EXPECT_NEAR(t.header.offset[2], 7350.194653, 1e-6);
  bool negative = false, positive = false;
  for (const LasPoint& p : t.points.records) negative |= p.z < 0, positive |= p.x > 0;
  EXPECT_TRUE(negative && positive);

  const LasFile evlr = read_las_file(sample("laspy/1_4_w_evlr.las"));
  ASSERT_EQ(evlr.header.evlrs.size(), 1u);
  EXPECT_EQ(evlr.header.evlrs[0].payload.size() + 60, 76u);  // "76 bytes longer than the point data"
  EXPECT_EQ(evlr.header.evlr_start, evlr.header.point_data_offset + 1000u * 30u);

  const LasFile eb = read_las_file(sample("pdal/extrabytes.las"));
  const std::vector<LasExtraBytes> desc = las_extra_bytes(eb.header, "extrabytes.las");
  std::size_t total = 0;
  for (const LasExtraBytes& d : desc) total += d.size;
  EXPECT_EQ(total, 27u);
  EXPECT_EQ(eb.points.extra_bytes_per_point, 27u);
  EXPECT_EQ(eb.points.extra_bytes.size(), 27u * 1065u);
  // Same points as simple.las plus the extra bytes.
  const LasFile simple = read_las_file(sample("pdal/simple.las"));
  ASSERT_EQ(simple.points.size(), eb.points.size());
  EXPECT_EQ(simple.points.records[10].x, eb.points.records[10].x);

  const LasFile autzen = read_las_file(sample("pdal/autzen_trim.las"));
  const auto keys = las_geotiff_keys(autzen.header, "autzen");
  ASSERT_TRUE(keys.has_value());
  EXPECT_FALSE(keys->keys.empty());
  const auto wkt = las_wkt(autzen.header);
  ASSERT_TRUE(wkt.has_value());
  EXPECT_NE(wkt->find("PROJCS"), std::string::npos);
}

void expect_same_header(const LasHeader& a, const LasHeader& b, bool bounds) {
  EXPECT_EQ(a.version(), b.version());
  EXPECT_EQ(a.point_format, b.point_format);
  EXPECT_EQ(a.point_record_length, b.point_record_length);
  EXPECT_EQ(a.point_count, b.point_count);
  EXPECT_EQ(a.points_by_return, b.points_by_return);
  EXPECT_EQ(a.scale, b.scale);
  EXPECT_EQ(a.offset, b.offset);
  if (bounds) {
    for (int k = 0; k < 3; ++k) {  // the writer recomputes them as raw · scale + offset: ulp-level
      EXPECT_NEAR(a.min[k], b.min[k], 1e-9 * std::abs(a.min[k]) + 1e-12);
      EXPECT_NEAR(a.max[k], b.max[k], 1e-9 * std::abs(a.max[k]) + 1e-12);
    }
  }
  EXPECT_EQ(a.file_source_id, b.file_source_id);
  EXPECT_EQ(a.global_encoding, b.global_encoding);
  EXPECT_EQ(a.project_guid, b.project_guid);
  EXPECT_EQ(a.system_identifier, b.system_identifier);
  EXPECT_EQ(a.generating_software, b.generating_software);
  EXPECT_EQ(a.creation_day, b.creation_day);
  EXPECT_EQ(a.creation_year, b.creation_year);
  EXPECT_EQ(a.vlrs, b.vlrs);
  EXPECT_EQ(a.evlrs, b.evlrs);
}

TEST(Las, RoundTripIsRecordIdentical) {
  ScratchDir dir;
  for (const Facts& f : kFacts) {
    SCOPED_TRACE(f.file);
    const LasFile a = read_las_file(sample(f.file));
    const std::string out = dir.file("copy.las");
    write_las_file(out, a);
    const LasFile b = read_las_file(out);
    const bool raw_quirk = std::string(f.file) == "laspy/simple1_3.las";
    expect_same_header(a.header, b.header, !raw_quirk);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      ASSERT_TRUE(a.points.records[i] == b.points.records[i]) << "record " << i;
    }
    EXPECT_EQ(a.points.extra_bytes, b.points.extra_bytes);
    if (raw_quirk) {  // the writer stores real bounds where the original had raw integers
      EXPECT_NEAR(b.header.min[1], 5800843.145, 1e-6);
    }
    // A second generation is byte-identical to the first.
    const std::string out2 = dir.file("copy2.las");
    write_las_file(out2, b);
    EXPECT_EQ(test::read_text(out), test::read_text(out2));
  }
}

TEST(Las, PointCloudView) {
  const PointCloud c = read_las(sample("pdal/1.2-with-color.las"));
  ASSERT_EQ(c.size(), 1065u);
  ASSERT_TRUE(c.has_rgb());
  ASSERT_TRUE(c.has_time());
  ASSERT_TRUE(c.has_intensity());
  const LasFile f = read_las_file(sample("pdal/1.2-with-color.las"));
  const LasPoint& p = f.points.records[5];
  EXPECT_DOUBLE_EQ(c.points[5].x(), p.x * f.header.scale[0] + f.header.offset[0]);
  EXPECT_DOUBLE_EQ(c.time[5], p.gps_time);
  EXPECT_EQ(c.intensity[5], p.intensity);
  std::uint16_t max_rgb = 0;
  for (const LasPoint& q : f.points.records) max_rgb = std::max({max_rgb, q.red, q.green, q.blue});
  const int shift = max_rgb < 256 ? 0 : 8;
  EXPECT_EQ(c.rgb[5][0], p.red >> shift);
  // Dispatch by extension goes to the same reader.
  EXPECT_EQ(read_point_cloud(sample("pdal/1.2-with-color.las")).size(), 1065u);
}

TEST(Las, LazIsRefusedClearly) {
  for (const char* f : {"pdal/simple.laz", "pdal/autzen_trim.laz", "laspy/1_4_w_evlr.laz"}) {
    SCOPED_TRACE(f);
    expect_input_error([&] { LasReader r(sample(f)); }, {f, "LAZ not supported yet"});
    expect_input_error([&] { read_point_cloud(sample(f)); }, {"LAZ not supported yet"});
  }
  // Detected by the laszip VLR too, when the format byte's compression bit is clear.
  std::string bytes = test::read_text(sample("pdal/simple.laz"));
  bytes[104] = static_cast<char>(bytes[104] & 0x3F);
  expect_input_error([&] { read_las_bytes(bytes, "vlr-only.laz"); }, {"LAZ not supported yet", "22204"});
}

TEST(Las, UtmRoundTripWithinResolution) {
  ScratchDir dir;
  PointCloud c = test::synthetic_cloud(5000, true, 500000.0, 5400000.0);
  for (auto& p : c.points) p.z() += 300.0;
  for (int minor : {2, 3, 4}) {
    SCOPED_TRACE(minor);
    LasWriteOptions opt;
    opt.version_minor = minor;
    opt.wkt = "PROJCS[\"WGS 84 / UTM zone 32N\"]";
    const std::string path = dir.file("utm.las");
    write_las(path, c, opt);
    const PointCloud r = read_las(path);
    ASSERT_EQ(r.size(), c.size());
    double worst = 0;
    for (std::size_t i = 0; i < c.size(); ++i) worst = std::max(worst, (r.points[i] - c.points[i]).cwiseAbs().maxCoeff());
    EXPECT_LE(worst, 0.5e-4 + 1e-9);  // half the 0.1 mm resolution
    for (std::size_t i = 0; i < c.size(); ++i) {
      ASSERT_DOUBLE_EQ(r.time[i], c.time[i]);
      ASSERT_EQ(r.rgb[i], c.rgb[i]);
      ASSERT_EQ(r.intensity[i], std::round(c.intensity[i]));
    }
    const LasFile f = read_las_file(path);
    EXPECT_EQ(f.header.version_minor, minor);
    EXPECT_EQ(f.header.scale[0], 1e-4);
    EXPECT_LE(f.header.offset[0], 500000.0 - 100.0 + 1.0);  // at or below the minimum
    EXPECT_EQ(std::fmod(f.header.offset[1], 1000.0), 0.0);   // and a round value
    EXPECT_EQ(las_wkt(f.header).value_or(""), opt.wkt);
  }
  // Too wide for int32 at 0.1 mm: refused, nothing written.
  PointCloud wide;
  wide.points = {{0, 0, 0}, {1e6, 0, 0}};
  expect_input_error([&] { write_las(dir.file("wide.las"), wide); }, {"wide.las", "int32", "resolution"});
  EXPECT_FALSE(std::filesystem::exists(dir.file("wide.las")));
  LasWriteOptions coarse;
  coarse.resolution = 1e-3;
  write_las(dir.file("wide.las"), wide, coarse);
  EXPECT_NEAR(read_las(dir.file("wide.las")).points[1].x(), 1e6, 1e-3);
}

// Formats the sample files lack (2, 5, 7–10) and every field's full bit width, per version.
TEST(Las, EveryFormatRoundTrips) {
  ScratchDir dir;
  std::uint32_t s = 12345;
  const auto next = [&s]() { return s = s * 1664525u + 1013904223u; };
  for (int format = 0; format <= 10; ++format) {
    for (int minor = 0; minor <= 4; ++minor) {
      if (!las_format_allowed(format, minor)) continue;
      SCOPED_TRACE("format " + std::to_string(format) + ", LAS 1." + std::to_string(minor));
      LasFile f;
      f.header.version_minor = static_cast<std::uint8_t>(minor);
      f.header.point_format = static_cast<std::uint8_t>(format);
      f.header.point_record_length = static_cast<std::uint16_t>(las_point_record_min_length(format) + 3);
      f.header.evlrs = {};
      if (minor >= 3) f.header.evlrs.push_back({0, "LASF_Spec", 65535, "waveform", std::string(40, 'w')});
      if (minor >= 4) f.header.evlrs.push_back({0, "georeg", 7, "test", std::string(70000, 'e')});  // > 64 KiB
      f.points.extra_bytes_per_point = 3;
      const bool ext = format >= 6;
      for (int i = 0; i < 300; ++i) {
        LasPoint p;
        p.x = static_cast<std::int32_t>(next());
        p.y = static_cast<std::int32_t>(next());
        p.z = static_cast<std::int32_t>(next());
        p.intensity = static_cast<std::uint16_t>(next());
        p.return_number = static_cast<std::uint8_t>(next() % (ext ? 16 : 8));
        p.number_of_returns = static_cast<std::uint8_t>(next() % (ext ? 16 : 8));
        p.classification = static_cast<std::uint8_t>(next() % (ext ? 256 : 32));
        p.classification_flags = static_cast<std::uint8_t>(next() % (ext ? 16 : 8));
        p.scanner_channel = ext ? static_cast<std::uint8_t>(next() % 4) : 0;
        p.scan_direction = next() % 2;
        p.edge_of_flight_line = next() % 2;
        p.user_data = static_cast<std::uint8_t>(next());
        p.scan_angle = ext ? static_cast<std::int16_t>(next()) : static_cast<std::int8_t>(next());
        p.point_source_id = static_cast<std::uint16_t>(next());
        if (las_format_has_gps_time(format)) p.gps_time = 1e9 + next() * 1e-3;
        if (las_format_has_rgb(format)) p.red = next(), p.green = next(), p.blue = next();
        if (format == 8 || format == 10) p.nir = static_cast<std::uint16_t>(next());
        if (format == 4 || format == 5 || format == 9 || format == 10) {
          p.wave_descriptor_index = static_cast<std::uint8_t>(next());
          p.wave_offset = (std::uint64_t{next()} << 32) | next();
          p.wave_size = next();
          p.wave_return_location = 1.5f;
          p.wave_dx = -2.5f, p.wave_dy = 0.25f, p.wave_dz = 1e-3f;
        }
        f.points.records.push_back(p);
        for (int k = 0; k < 3; ++k) f.points.extra_bytes.push_back(static_cast<char>(next()));
      }
      write_las_file(dir.file("f.las"), f);
      const LasFile g = read_las_file(dir.file("f.las"));
      ASSERT_EQ(g.points.size(), 300u);
      for (std::size_t i = 0; i < 300; ++i) ASSERT_TRUE(f.points.records[i] == g.points.records[i]) << "record " << i;
      EXPECT_EQ(g.points.extra_bytes, f.points.extra_bytes);
      EXPECT_EQ(g.header.evlrs, f.header.evlrs);
    }
  }
}

TEST(Las, StreamingEqualsWholeFile) {
  const LasFile whole = read_las_file(sample("pdal/autzen_trim.las"));
  LasReader reader(sample("pdal/autzen_trim.las"));
  ScratchDir dir;
  LasWriter writer(dir.file("streamed.las"), reader.header());
  LasPoints chunk;
  std::size_t at = 0, chunks = 0;
  while (reader.read_chunk(777, chunk) > 0) {
    ASSERT_LE(chunk.size(), 777u);
    for (std::size_t i = 0; i < chunk.size(); ++i) ASSERT_TRUE(chunk.records[i] == whole.points.records[at + i]);
    at += chunk.size();
    ++chunks;
    writer.write(chunk);
  }
  EXPECT_EQ(at, whole.points.size());
  EXPECT_EQ(chunks, (110000 + 776) / 777u);
  EXPECT_FALSE(std::filesystem::exists(dir.file("streamed.las")));  // not before close()
  writer.close();
  const LasFile again = read_las_file(dir.file("streamed.las"));
  expect_same_header(whole.header, again.header, true);
  // From memory, too.
  const std::string bytes = test::read_text(sample("pdal/autzen_trim.las"));
  EXPECT_EQ(read_las_bytes(bytes, "mem").size(), 110000u);
}

TEST(Las, AbandonedWriterLeavesNothing) {
  ScratchDir dir;
  {
    LasWriter writer(dir.file("half.las"), read_las_file(sample("pdal/simple.las")).header);
  }
  EXPECT_EQ(dir.entries(), 0u);
}

template <typename T>
std::string patched(std::string bytes, std::size_t at, T v) {
  std::memcpy(bytes.data() + at, &v, sizeof(T));
  return bytes;
}

TEST(Las, MalformedHeadersNameTheField) {
  ScratchDir dir;
  const std::string good = test::read_text(sample("pdal/simple.las"));
  const std::string good14 = test::read_text(sample("pdal/test1_4.las"));
  const auto expect = [&](const std::string& name, const std::string& bytes, std::initializer_list<std::string> phrases) {
    SCOPED_TRACE(name);
    const std::string path = dir.write(name, bytes);
    expect_input_error([&] { LasReader r(path); }, phrases);
    expect_input_error([&] { read_las_bytes(bytes, name); }, phrases);
  };
  std::string sig = good;
  sig[0] = 'X';
  expect("signature.las", sig, {"signature.las", "file signature", "LASF"});
  std::string ver = good;
  ver[25] = 7;
  expect("version.las", ver, {"'version' = 1.7", "unsupported"});
  expect("header_size.las", patched<std::uint16_t>(good, 94, 100), {"'header size' = 100", "smaller"});
  expect("offset_small.las", patched<std::uint32_t>(good, 96, 100),
         {"'point data offset' = 100", "smaller than the header size 227"});
  expect("offset_beyond.las", patched<std::uint32_t>(good, 96, 10000000), {"'point data offset' = 10000000", "beyond"});
  expect("format.las", patched<std::uint8_t>(good, 104, 11), {"'point data format' = 11"});
  expect("format_version.las", patched<std::uint8_t>(good, 104, 6), {"'point data format' = 6", "LAS 1.2"});
  expect("record_length.las", patched<std::uint16_t>(good, 105, 20),
         {"'point data record length' = 20", "minimum 34", "format 3"});
  expect("count.las", patched<std::uint32_t>(good, 107, 4000000000u), {"'number of point records' = 4000000000"});
  expect("count64.las", patched<std::uint64_t>(good14, 247, 1ull << 62), {"'number of point records'"});
  expect("scale.las", patched<double>(good, 131, 0.0), {"'x scale factor' = 0"});
  expect("vlr_count.las", patched<std::uint32_t>(good, 100, 3), {"VLR 0", "point data offset"});
  expect("evlr.las", patched<std::uint64_t>(test::read_text(sample("laspy/1_4_w_evlr.las")), 235, 100),
         {"start of first extended variable length record"});
  expect("truncated.las", good.substr(0, 100), {"smaller than the 227-byte"});
  expect("truncated_points.las", good.substr(0, good.size() - 1), {"'number of point records' = 1065"});
}

}  // namespace
}  // namespace georeg::io
