// Bad input: the shipped corpus (tests/data/io, see its README) and generated cases. Every case
// must raise io::InputError naming the file, the record and the expectation; none may crash,
// read out of bounds or allocate from an absurd header count.

#include "io/kitti_bin.hpp"
#include "io/pcd.hpp"
#include "io/ply.hpp"
#include "io/point_cloud_io.hpp"
#include "io/xyz_text.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace georeg::io {
namespace {

using test::expect_input_error;

struct CorpusCase {
  const char* file;
  const char* record;
  const char* phrase;
};

class Corpus : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(Corpus, RaisesInputErrorNamingFileRecordAndProblem) {
  const CorpusCase& c = GetParam();
  const std::string path = test::repo_test_path(std::string("io/") + c.file);
  expect_input_error([&] { read_point_cloud(path); }, {path, c.record, c.phrase});
}

INSTANTIATE_TEST_SUITE_P(
    Files, Corpus,
    ::testing::Values(CorpusCase{"truncated_binary.pcd", "point 1", "ends inside point 1 of POINTS 4"},
                      CorpusCase{"missing_z.pcd", "header line 3", "no field 'z'"},
                      CorpusCase{"bad_keyword.pcd", "header line 7", "unknown header keyword 'COLOUR'"},
                      CorpusCase{"non_numeric.pcd", "line 14", "(field 'y') is 'abc', expected a number"},
                      CorpusCase{"huge_count.pcd", "point 1", "POINTS 1099511627776"},
                      CorpusCase{"unsupported_type.pcd", "header line 5", "unsupported"},
                      CorpusCase{"empty.pcd", "", "file is empty"},
                      CorpusCase{"bad_format.ply", "header line 2", "bad format line"},
                      CorpusCase{"truncated.ply", "point 2", "truncated"},
                      CorpusCase{"huge_count.ply", "point 1", "truncated"},
                      CorpusCase{"ten_bytes.bin", "10 bytes", "not a multiple of 16"},
                      CorpusCase{"non_numeric.xyz", "line 4", "'x8', expected a number"}),
    [](const ::testing::TestParamInfo<CorpusCase>& info) {
      std::string name = info.param.file;
      for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
      return name;
    });

TEST(BadInput, MissingFileInEveryFormat) {
  for (const char* name : {"nope.pcd", "nope.ply", "nope.bin", "nope.3d", "nope.xyz"}) {
    const std::string path = test::repo_test_path(std::string("io/") + name);
    expect_input_error([&] { read_point_cloud(path); }, {path, "cannot open file", "No such file"});
  }
}

TEST(BadInput, EmptyFileInEveryFormat) {
  test::ScratchDir dir;
  for (const char* name : {"e.ply", "e.bin", "e.3d", "e.txt"}) {
    const std::string path = dir.write(name, "");
    expect_input_error([&] { read_point_cloud(path); }, {path, "file is empty"});
  }
}

const std::string kPcdXyz = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

TEST(BadInput, PcdHeaderErrors) {
  test::ScratchDir dir;
  const auto check = [&](const char* name, const std::string& text, std::initializer_list<std::string> phrases) {
    const std::string path = dir.write(name, text);
    std::vector<std::string> all = {path};
    all.insert(all.end(), phrases);
    try {
      read_pcd(path);
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      for (const std::string& p : all) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  check("mismatch.pcd", kPcdXyz + "WIDTH 10\nHEIGHT 2\nPOINTS 21\nDATA ascii\n",
        {"header line 8", "POINTS 21 but WIDTH * HEIGHT = 10 * 2 = 20"});
  check("size_count.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        {"header line 2", "SIZE has 2 values but FIELDS lists 3"});
  check("width.pcd", kPcdXyz + "WIDTH -3\nPOINTS 1\nDATA ascii\n", {"header line 6", "WIDTH expects one non-negative integer"});
  check("data.pcd", kPcdXyz + "WIDTH 1\nPOINTS 1\nDATA zipped\n", {"header line 8", "'zipped'", "ascii, binary or binary_compressed"});
  check("nodata.pcd", kPcdXyz + "WIDTH 1\nPOINTS 1\n", {"no DATA line"});
  check("count.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n",
        {"header line 4", "field 'y' has COUNT 2, expected 1"});
  check("rgb.pcd", "FIELDS x y z rgb\nSIZE 4 4 4 1\nTYPE F F F U\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n",
        {"header line 2", "'rgb' has SIZE 1, expected 4"});
  check("bigcount.pcd", "FIELDS x y z histogram\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 16777216\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        {"header line 7", "a point has 16777219 values"});
  check("notpcd.pcd", "\x89PNG\r\n\x1a\n", {"header line 1", "unknown header keyword"});
}

TEST(BadInput, PcdDataErrors) {
  test::ScratchDir dir;
  const std::string ascii = kPcdXyz + "WIDTH 3\nPOINTS 3\nDATA ascii\n";
  expect_input_error([&] { read_pcd(dir.write("few.pcd", ascii + "1 2 3\n4 5 6\n")); },
                     {"few.pcd", "line 11", "file ends after 2 of POINTS 3 points"});
  expect_input_error([&] { read_pcd(dir.write("width.pcd", ascii + "1 2 3\n4 5\n7 8 9\n")); },
                     {"width.pcd", "line 10", "point 1 has 2 values, expected 3"});
  // 2^40 ascii points in a few bytes: refused by the size bound, not by bad_alloc.
  expect_input_error([&] { read_pcd(dir.write("huge.pcd", kPcdXyz + "WIDTH 1099511627776\nPOINTS 1099511627776\nDATA ascii\n1 2 3\n")); },
                     {"huge.pcd", "line 10", "file ends after 1 of POINTS 1099511627776 points"});

  // binary_compressed: size header and payload checks.
  const std::string comp = kPcdXyz + "WIDTH 2\nPOINTS 2\nDATA binary_compressed\n";
  const auto sizes = [](std::uint32_t packed, std::uint32_t unpacked) {
    std::string s(8, '\0');
    std::memcpy(&s[0], &packed, 4);
    std::memcpy(&s[4], &unpacked, 4);
    return s;
  };
  expect_input_error([&] { read_pcd(dir.write("c1.pcd", comp + "abc")); }, {"c1.pcd", "lacks its 8-byte size header"});
  expect_input_error([&] { read_pcd(dir.write("c2.pcd", comp + sizes(100, 24) + "xy")); },
                     {"c2.pcd", "compressed size 100 bytes, but only 2 bytes follow"});
  expect_input_error([&] { read_pcd(dir.write("c3.pcd", comp + sizes(2, 4000000000u) + "xy")); },
                     {"c3.pcd", "uncompressed size 4000000000 bytes, expected POINTS 2 * 12 bytes"});
  expect_input_error([&] { read_pcd(dir.write("c4.pcd", comp + sizes(3, 24) + std::string("\x1f\x01\x02", 3))); },
                     {"c4.pcd", "LZF-compressed data is corrupt"});
  const std::string big = kPcdXyz + "WIDTH 100000000\nPOINTS 100000000\nDATA binary_compressed\n";
  expect_input_error([&] { read_pcd(dir.write("c5.pcd", big + sizes(2, 1200000000u) + "xy")); },
                     {"c5.pcd", "cannot expand to the declared 1200000000 bytes"});
}

const std::string kPlyXyz = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n";

TEST(BadInput, PlyHeaderErrors) {
  test::ScratchDir dir;
  expect_input_error([&] { read_ply(dir.write("magic.ply", "PLY\nformat ascii 1.0\n")); },
                     {"magic.ply", "header line 1", "magic word 'ply'"});
  expect_input_error([&] { read_ply(dir.write("ver.ply", "ply\nformat ascii 2.0\n" + kPlyXyz + "end_header\n")); },
                     {"ver.ply", "header line 2", "bad format line"});
  expect_input_error([&] { read_ply(dir.write("noend.ply", "ply\nformat ascii 1.0\n" + kPlyXyz)); },
                     {"noend.ply", "no end_header line"});
  expect_input_error([&] { read_ply(dir.write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n")); },
                     {"type.ply", "header line 4", "unsupported property type 'half'"});
  expect_input_error(
      [&] { read_ply(dir.write("nox.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n1 2\n")); },
      {"nox.ply", "header line 3", "no property 'x'"});
  expect_input_error([&] { read_ply(dir.write("noformat.ply", "ply\n" + kPlyXyz + "end_header\n")); },
                     {"noformat.ply", "no format line"});
  expect_input_error([&] { read_ply(dir.write("kw.ply", "ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n")); },
                     {"kw.ply", "header line 3", "unknown header keyword 'elemnt'"});
  expect_input_error([&] { read_ply(dir.write("novertex.ply", "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int i\nend_header\n")); },
                     {"novertex.ply", "no 'element vertex'"});
  expect_input_error([&] { read_ply(dir.write("prop.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n")); },
                     {"prop.ply", "header line 3", "property before any element"});
}

TEST(BadInput, PlyDataErrors) {
  test::ScratchDir dir;
  const std::string ascii = "ply\nformat ascii 1.0\n" + kPlyXyz + "end_header\n";
  expect_input_error([&] { read_ply(dir.write("nan.ply", ascii + "1 2 3\n4 five 6\n")); },
                     {"nan.ply", "line 9", "property 'y' of point 1 is 'five', expected a number"});
  expect_input_error([&] { read_ply(dir.write("few.ply", ascii + "1 2 3\n")); },
                     {"few.ply", "line 9", "file ends after 1 of 2 points"});
  expect_input_error([&] { read_ply(dir.write("extra.ply", ascii + "1 2 3 4\n")); },
                     {"extra.ply", "line 8", "point 0 has 4 values, expected 3"});
  expect_input_error(
      [&] { read_ply(dir.write("hugea.ply", "ply\nformat ascii 1.0\nelement vertex 1099511627776\nproperty float x\n"
                                            "property float y\nproperty float z\nend_header\n1 2 3\n")); },
      {"hugea.ply", "line 9", "file ends after 1 of 1099511627776 points"});
  // A list element before the vertices whose list runs past the end of the file.
  std::string faces = "ply\nformat binary_little_endian 1.0\nelement face 1099511627776\nproperty list uchar int idx\n" +
                      kPlyXyz + "end_header\n";
  faces += std::string("\x03\x01\x00\x00\x00\x02\x00\x00\x00\x03\x00\x00\x00\xff", 14);
  expect_input_error([&] { read_ply(dir.write("faces.ply", faces)); },
                     {"faces.ply", "element 'face' record 1", "property 'idx'", "truncated"});
  // Fixed-size element before the vertices, declared larger than the file.
  const std::string fixed = "ply\nformat binary_big_endian 1.0\nelement camera 1000\nproperty double f\n" + kPlyXyz +
                            "end_header\n" + std::string(16, '\0');
  expect_input_error([&] { read_ply(dir.write("fixed.ply", fixed)); }, {"fixed.ply", "element 'camera' record 2", "truncated"});
}

// Found by tests/fuzz (fuzz_ply): a binary file with an element of 0 records and no properties
// before the vertices divided by its record size of 0 (SIGFPE). Legal PLY: it must read.
TEST(BadInput, PlyEmptyElementWithoutPropertiesBeforeVertex) {
  test::ScratchDir dir;
  const std::string header = "element empty 0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                             "end_header\n";
  const float xyz[3] = {1.0f, -2.0f, 3.5f};
  std::string binary(sizeof(xyz), '\0');
  std::memcpy(binary.data(), xyz, sizeof(xyz));
  for (const std::string& text : {"ply\nformat binary_little_endian 1.0\n" + header + binary,
                                  "ply\nformat ascii 1.0\n" + header + "1 -2 3.5\n"}) {
    const PointCloud from_file = read_ply(dir.write("empty_element.ply", text));
    const PointCloud from_bytes = read_ply_bytes(text, "empty_element.ply");
    for (const PointCloud* c : {&from_file, &from_bytes}) {
      ASSERT_EQ(c->size(), 1u);
      EXPECT_EQ(c->points[0], Eigen::Vector3d(1.0, -2.0, 3.5));
    }
  }
}

TEST(BadInput, KittiSizeNamedInMessage) {
  test::ScratchDir dir;
  expect_input_error([&] { read_kitti_bin(dir.write("odd.bin", std::string(33, '\0'))); },
                     {"odd.bin", "file size 33 bytes is not a multiple of 16"});
}

}  // namespace
}  // namespace georeg::io
